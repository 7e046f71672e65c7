# readline (libreadline-dev) has no CMake config: the session's line editing and history.
find_library(READLINE_LIBRARY readline REQUIRED)
find_path(READLINE_INCLUDE_DIR readline/readline.h REQUIRED)

add_executable(placewise main.cc commands.cc commands.h common.cc common.h eval.cc perception.cc
                         perception_commands.cc perception_commands.h plan.cc)
target_link_libraries(placewise PRIVATE placewise::agent placewise::arm placewise::solver placewise::render
                                        placewise::perception placewise::eval
                                        CLI11::CLI11 nlohmann_json::nlohmann_json ${READLINE_LIBRARY})
target_include_directories(placewise SYSTEM PRIVATE ${READLINE_INCLUDE_DIR})
target_compile_options(placewise PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(placewise PRIVATE PLACEWISE_VERSION="${PROJECT_VERSION}")
install(TARGETS placewise RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
