# readline (libreadline-dev) has no CMake config: the session's line editing and history.
find_library(READLINE_LIBRARY readline REQUIRED)
find_path(READLINE_INCLUDE_DIR readline/readline.h REQUIRED)

# What the binary and its point-cloud plug-in share: error reporting, reading scenes.
add_library(placewise_cli_support STATIC support.cc support.h)
set_target_properties(placewise_cli_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(placewise_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(placewise_cli_support PUBLIC placewise::scene placewise::language
                                                   nlohmann_json::nlohmann_json)
target_compile_options(placewise_cli_support PRIVATE ${PLACEWISE_WARNINGS})

# Where an installed binary finds the plug-in, relative to its own folder.
file(RELATIVE_PATH PLACEWISE_PLUGIN_RELDIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/placewise")

add_executable(placewise main.cc commands.cc commands.h common.cc common.h eval.cc perception.cc
                         perception_commands.cc perception_commands.h plan.cc)
target_link_libraries(placewise PRIVATE placewise_cli_support placewise::agent placewise::arm
                                        placewise::solver placewise::render placewise::perception
                                        placewise::eval CLI11::CLI11 nlohmann_json::nlohmann_json
                                        ${READLINE_LIBRARY} ${CMAKE_DL_LIBS})
target_compile_definitions(placewise PRIVATE PLACEWISE_PLUGIN_RELDIR="${PLACEWISE_PLUGIN_RELDIR}")
target_include_directories(placewise SYSTEM PRIVATE ${READLINE_INCLUDE_DIR})
target_compile_options(placewise PRIVATE ${PLACEWISE_WARNINGS})
target_compile_definitions(placewise PRIVATE PLACEWISE_VERSION="${PROJECT_VERSION}")
install(TARGETS placewise RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The point-cloud commands (PCL, VTK, OpenCV calib3d) as a plug-in the binary loads for
# `scene render-rgbd` and `scene import --cloud` only: every other command starts without them.
# In the build tree it sits beside the binary; installed, in <libdir>/placewise.
add_library(placewise_cli_cloud MODULE cloud_plugin.cc)
target_link_libraries(placewise_cli_cloud PRIVATE placewise_cli_support placewise::perception_cloud
                                                  placewise::perception placewise::scene
                                                  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(placewise_cli_cloud PRIVATE ${PLACEWISE_WARNINGS})
set_target_properties(placewise_cli_cloud PROPERTIES PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/..;$ORIGIN")
add_dependencies(placewise placewise_cli_cloud)
install(TARGETS placewise_cli_cloud LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/placewise)
