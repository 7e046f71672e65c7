placewise_test(eval_tests
  SOURCES runner_test.cc scenario_test.cc spatial_test.cc plan_offline.h
  LIBS placewise::eval placewise::agent nlohmann_json::nlohmann_json)
