placewise_test(cli_tests
  SOURCES cli_test.cc
  LIBS placewise::scene nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(cli_tests placewise)

placewise_test(perception_cli_tests
  SOURCES perception_cli_test.cc
  LIBS placewise::scene nlohmann_json::nlohmann_json)
target_compile_definitions(perception_cli_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(perception_cli_tests placewise)
