placewise_module(constraints
  SOURCES constraint.cc placement_problem.cc
  HEADERS constraint.h placement_problem.h relations.h
  DEPENDS placewise::scene
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
