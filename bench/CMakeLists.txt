add_executable(placement_bench placement_bench.cc)
target_link_libraries(placement_bench PRIVATE placewise::solver placewise_testing)
target_compile_options(placement_bench PRIVATE ${PLACEWISE_WARNINGS})
