placewise_test(constraints_tests
  SOURCES constraint_test.cc relations_test.cc placement_problem_test.cc
  LIBS placewise::constraints)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/phrase_test.cc)
  placewise_test(phrase_tests SOURCES phrase_test.cc LIBS placewise::constraints)
endif()
