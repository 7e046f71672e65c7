placewise_test(execution_tests
  SOURCES immediate_executor_test.cc executor_contract.h
  LIBS placewise::execution placewise::scene)
