placewise_test(constraints_tests
  SOURCES constraint_test.cc placement_problem_test.cc relations_test.cc
  LIBS placewise::constraints Ceres::ceres)
