placewise_module(solver
  SOURCES placement_solver.cc
  HEADERS placement_solver.h
  DEPENDS placewise::constraints
  PRIVATE_DEPENDS Ceres::ceres NLopt::nlopt)
