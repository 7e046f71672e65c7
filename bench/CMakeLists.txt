add_executable(placement_bench placement_bench.cc)
target_link_libraries(placement_bench PRIVATE placewise::solver placewise_testing)
target_compile_options(placement_bench PRIVATE ${PLACEWISE_WARNINGS})

add_executable(primitives_bench primitives_bench.cc)
target_link_libraries(primitives_bench PRIVATE placewise::language placewise::solver placewise_testing Ceres::ceres
                                               benchmark::benchmark)
target_compile_options(primitives_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(primitives_bench PRIVATE PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(agent_bench agent_bench.cc)
target_link_libraries(agent_bench PRIVATE placewise::agent)
target_compile_options(agent_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(agent_bench PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>"
                                               PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(agent_bench placewise)

add_executable(arm_bench arm_bench.cc)
target_link_libraries(arm_bench PRIVATE placewise::arm placewise::solver placewise_testing)
target_compile_options(arm_bench PRIVATE ${PLACEWISE_WARNINGS})

add_executable(detections_bench detections_bench.cc)
target_link_libraries(detections_bench PRIVATE placewise::perception)
target_include_directories(detections_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(detections_bench PRIVATE ${PLACEWISE_WARNINGS})

add_executable(cloud_bench cloud_bench.cc)
target_link_libraries(cloud_bench PRIVATE placewise::perception_cloud placewise_testing)
target_compile_options(cloud_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(cloud_bench PRIVATE PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(eval_bench eval_bench.cc)
target_link_libraries(eval_bench PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(eval_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(eval_bench PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>"
                                              PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(eval_bench placewise)

add_executable(language_bench language_bench.cc)
target_link_libraries(language_bench PRIVATE placewise::eval placewise::language)
target_include_directories(language_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(language_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(language_bench PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>"
                                                  PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(language_bench placewise)

add_executable(startup_bench startup_bench.cc)
target_compile_options(startup_bench PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(startup_bench PRIVATE PLACEWISE_BINARY="$<TARGET_FILE:placewise>"
                           PLACEWISE_CLOUD_PLUGIN="$<TARGET_FILE:placewise_cli_cloud>"
                           PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(startup_bench placewise)

add_executable(grammar_scaling_bench grammar_scaling_bench.cc)
target_link_libraries(grammar_scaling_bench PRIVATE placewise::language)
target_include_directories(grammar_scaling_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(grammar_scaling_bench PRIVATE ${PLACEWISE_WARNINGS})
