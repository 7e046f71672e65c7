include(GoogleTest)

# placewise_test(<name> SOURCES ... LIBS ...): one GoogleTest executable, its tests registered
# with CTest one by one.
function(placewise_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${PLACEWISE_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    PLACEWISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PLACEWISE_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  # Test names carry the executable ("solver_tests.PlacementSolver.DeterministicBitForBit"), so
  # `ctest -R solver_tests` selects one module.
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(scene)
add_subdirectory(execution)
add_subdirectory(constraints)
add_subdirectory(language)
add_subdirectory(solver)
add_subdirectory(render)
add_subdirectory(perception)
add_subdirectory(arm)
add_subdirectory(agent)
add_subdirectory(eval)
add_subdirectory(facade)
add_subdirectory(cli)

# A small downstream project uses the installed package through find_package.
add_test(NAME downstream.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DPYTHON=${PLACEWISE_PYTHON_EXECUTABLE} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/downstream
                 # A sanitized build's libraries need a consumer compiled the same way.
                 -DCXX=${CMAKE_CXX_COMPILER}
                 "-DFLAGS=$<$<BOOL:${PLACEWISE_SANITIZE}>:-fsanitize=address,undefined>"
                 -P ${PROJECT_SOURCE_DIR}/tests/downstream.cmake)
set_tests_properties(downstream.find_package PROPERTIES TIMEOUT 600)

# The guides in docs/ run as they are written: every sh (and python) block, its output checked.
set(guide_python ${PLACEWISE_PYTHON_EXECUTABLE})
if(NOT guide_python)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(guide_python ${Python3_EXECUTABLE})
endif()
# (without the Python module, a guide's python blocks are skipped)
set(guide_flags "")
if(NOT PLACEWISE_BUILD_PYTHON)
  set(guide_flags --no-python)
endif()
foreach(guide IN ITEMS sessions evaluation)
  add_test(NAME docs.${guide}
           COMMAND ${guide_python} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_guide.py
                   ${PROJECT_SOURCE_DIR}/docs/${guide}.md --bin-dir $<TARGET_FILE_DIR:placewise>
                   --source-dir ${PROJECT_SOURCE_DIR} --python-path ${PROJECT_BINARY_DIR}/python
                   ${guide_flags})
  set_tests_properties(docs.${guide} PROPERTIES TIMEOUT 600)
endforeach()
if(PLACEWISE_BUILD_PYTHON)
  add_test(NAME docs.python
           COMMAND ${PLACEWISE_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_guide.py
                   ${PROJECT_SOURCE_DIR}/docs/python.md --bin-dir $<TARGET_FILE_DIR:placewise>
                   --source-dir ${PROJECT_SOURCE_DIR} --python-path ${PROJECT_BINARY_DIR}/python)
endif()

# The Python module's tests (unittest, Debian's python3), one CTest test per method.
if(PLACEWISE_BUILD_PYTHON)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_placewise.py python_tests REGEX "^    def test_")
  foreach(line IN LISTS python_tests)
    string(REGEX REPLACE "^    def (test_[a-z0-9_]+).*" "\\1" method "${line}")
    add_test(NAME python.${method}
             COMMAND ${PLACEWISE_PYTHON_EXECUTABLE} -m unittest test_placewise.PlacewiseTest.${method}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${method} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PLACEWISE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
  # The Python example runs as the README says, from the build tree.
  add_test(NAME python.example_quickstart
           COMMAND ${PLACEWISE_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(python.example_quickstart PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
