add_executable(placewise main.cc commands.cc commands.h common.cc common.h)
target_link_libraries(placewise PRIVATE placewise::solver placewise::render CLI11::CLI11
                                        nlohmann_json::nlohmann_json)
target_compile_options(placewise PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(placewise PRIVATE PLACEWISE_VERSION="${PROJECT_VERSION}")
install(TARGETS placewise RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
