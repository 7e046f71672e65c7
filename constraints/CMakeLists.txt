set(constraints_sources constraint.cc placement_problem.cc)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/phrase.cc)
  list(APPEND constraints_sources phrase.cc)
endif()
placewise_module(constraints
  SOURCES ${constraints_sources}
  HEADERS constraint.h phrase.h placement_problem.h relations.h
  DEPENDS placewise::scene
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
