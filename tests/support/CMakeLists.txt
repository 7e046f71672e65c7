# Random scenes and requests shared by the property tests and the benchmarks (not installed).
add_library(placewise_testing STATIC random_scenes.cc random_scenes.h)
target_include_directories(placewise_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(placewise_testing PUBLIC placewise::constraints)
target_compile_options(placewise_testing PRIVATE ${PLACEWISE_WARNINGS})
