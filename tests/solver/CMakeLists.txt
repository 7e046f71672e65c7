placewise_test(solver_tests
  SOURCES placement_solver_test.cc property_test.cc
  LIBS placewise::solver)
