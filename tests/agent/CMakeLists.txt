placewise_test(agent_tests
  SOURCES react_parser_test.cc
  LIBS placewise::agent)
