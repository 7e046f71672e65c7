placewise_test(facade_tests
  SOURCES facade_test.cc
  LIBS placewise::facade)
