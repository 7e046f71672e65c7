placewise_test(language_tests
  SOURCES command_test.cc lexicon_test.cc location_test.cc reference_test.cc text_test.cc
  LIBS placewise::language)
