placewise_test(eval_tests
  SOURCES runner_test.cc scenario_test.cc spatial_test.cc plan_offline.h
  LIBS placewise::eval placewise::agent nlohmann_json::nlohmann_json)

# The blind suites are frozen: written once by someone who had not read the code, never edited
# after (DEVELOPERS.md). Their checksums are committed beside them; any edit fails here.
add_test(NAME eval.blind_suite_frozen
         COMMAND sha256sum --check --strict paraphrase.sha256 blind2.sha256 blind3.sha256 blind4.sha256
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/eval/suites)
# Every suite validates against its scenes: objects named in goals exist, scenes parse.
foreach(suite paper extended paraphrase dev dev2 blind2 blind3 blind4)
  add_test(NAME eval.suite_checks.${suite}
           COMMAND placewise eval check ${PROJECT_SOURCE_DIR}/eval/suites/${suite}.json)
endforeach()
