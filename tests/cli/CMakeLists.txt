placewise_test(cli_tests
  SOURCES cli_test.cc
  LIBS placewise::scene nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(cli_tests placewise)

# scene import and --perception sim (perception/); "perception" in the names for ctest -R.
placewise_test(cli_perception_tests
  SOURCES perception_cli_test.cc
  LIBS placewise::perception nlohmann_json::nlohmann_json)
target_compile_definitions(cli_perception_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(cli_perception_tests placewise)

# scene render-rgbd → scene import --cloud.
placewise_test(cli_perception_cloud_tests
  SOURCES cloud_cli_test.cc
  LIBS placewise::scene nlohmann_json::nlohmann_json)
target_compile_definitions(cli_perception_cloud_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(cli_perception_cloud_tests placewise)

# Hostile input and misbehaving model servers (a loopback fake server, as tests/agent has).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
placewise_test(cli_reliability_tests
  SOURCES reliability_cli_test.cc
  LIBS nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB Threads::Threads)
target_compile_definitions(cli_reliability_tests PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>")
add_dependencies(cli_reliability_tests placewise)
