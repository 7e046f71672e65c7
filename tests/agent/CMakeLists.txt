placewise_test(agent_tests
  SOURCES react_parser_test.cc offline_planner_test.cc session_test.cc
  LIBS placewise::agent)

# Debian's cpp-httplib is a compiled library (libcpp-httplib.so) whose header must be included
# with the library's build flags (OpenSSL, zlib, brotli), hence pkg-config rather than the bare
# header.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
placewise_test(agent_model_tests
  SOURCES model_backends_test.cc model_agent_test.cc
  LIBS placewise::agent nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB Threads::Threads)
