# libFuzzer targets, one per parser (-DPLACEWISE_FUZZ=ON with clang; bench/fuzz runs them).
# Every input either parses or fails with the parser's documented error; anything else — another
# exception, a crash, a leak, a sanitizer report — is a finding.
# Without PLACEWISE_FUZZ (a Release build with the benchmarks) the same targets are built with
# replay_main.cc instead of libFuzzer: bench/fuzz times the fuzzers' corpus on them, the parsers'
# own time without the sanitizers' and the coverage's.
set(PLACEWISE_FUZZ_TARGETS scene constraints detections suite phrase command react reply mesh cloud)
foreach(target ${PLACEWISE_FUZZ_TARGETS})
  if(PLACEWISE_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cc)
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target}_fuzz ${target}_fuzz.cc replay_main.cc)
  endif()
endforeach()
target_link_libraries(scene_fuzz PRIVATE placewise::scene)
target_link_libraries(constraints_fuzz PRIVATE placewise::constraints)
target_link_libraries(detections_fuzz PRIVATE placewise::perception)
target_link_libraries(suite_fuzz PRIVATE placewise::eval)
target_link_libraries(phrase_fuzz PRIVATE placewise::language)
target_link_libraries(command_fuzz PRIVATE placewise::language)
target_link_libraries(react_fuzz PRIVATE placewise::agent)
target_link_libraries(reply_fuzz PRIVATE placewise::agent nlohmann_json::nlohmann_json)
target_link_libraries(mesh_fuzz PRIVATE placewise::scene)
target_link_libraries(cloud_fuzz PRIVATE placewise::perception_cloud)
