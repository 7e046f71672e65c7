placewise_test(solver_tests
  SOURCES placement_solver_test.cc property_test.cc solver_test_util.h
  LIBS placewise::solver placewise_testing)
