# Installs placewise from BUILD_DIR into a temporary prefix, moves the prefix to another folder,
# then configures, builds and runs against the moved prefix with find_package(placewise):
# examples/downstream (every component) and examples/solver_only (a CXX-only project that asks
# for the solver component alone). The installed CMake files must not name the folders the
# package was built or first installed in.
set(first "${WORK_DIR}/install")
set(prefix "${WORK_DIR}/moved/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${first}"
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "install failed")
endif()
file(MAKE_DIRECTORY "${WORK_DIR}/moved")
file(RENAME "${first}" "${prefix}")
file(GLOB_RECURSE exported "${prefix}/*.cmake")
foreach(file IN LISTS exported)
  file(READ "${file}" text)
  foreach(folder IN ITEMS "${first}" "${BUILD_DIR}" "${SOURCE_DIR}")
    string(FIND "${text}" "${folder}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${folder}: the install cannot move")
    endif()
  endforeach()
endforeach()

function(build_and_run project)
  execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/${project}"
                          -B "${WORK_DIR}/${project}" -DCMAKE_BUILD_TYPE=Release
                          "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX}"
                          "-DCMAKE_CXX_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}"
                  RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "configuring examples/${project} failed")
  endif()
  execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/${project}" RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "building examples/${project} failed")
  endif()
  foreach(program IN LISTS ARGN)
    execute_process(COMMAND "${WORK_DIR}/${project}/${program}" RESULT_VARIABLE status OUTPUT_QUIET)
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "examples/${project}: ${program} failed")
    endif()
  endforeach()
endfunction()

build_and_run(solver_only solve)
build_and_run(downstream place_mug plan_bowl facade)
# The installed command runs from the moved prefix too.
execute_process(COMMAND "${prefix}/bin/placewise" --version RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the installed placewise does not run from the moved prefix")
endif()
# ... and finds the shipped scenes and suites in the prefix, from any folder.
file(MAKE_DIRECTORY "${WORK_DIR}/elsewhere")
execute_process(COMMAND "${prefix}/bin/placewise" plan --scene scenes/fruits.json --arm none
                        "put the banana in the bowl"
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the installed placewise does not find scenes/fruits.json in its prefix")
endif()
execute_process(COMMAND "${prefix}/bin/placewise" eval check eval/suites/paper.json
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the installed placewise does not find eval/suites/paper.json in its prefix")
endif()
# The point-cloud commands load their plug-in from the moved prefix: a synthetic view of a
# shipped scene, imported back.
execute_process(COMMAND "${prefix}/bin/placewise" scene render-rgbd scenes/fruits.json -o view
                        --width 160 --height 120
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the installed placewise does not load its point-cloud plug-in")
endif()
execute_process(COMMAND "${prefix}/bin/placewise" scene import --cloud view/cloud.pcd
                        --camera view/scene_camera.json -o imported.json
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR NOT EXISTS "${WORK_DIR}/elsewhere/imported.json")
  message(FATAL_ERROR "the installed placewise does not import a cloud through its plug-in")
endif()
# ... while the binary itself links no PCL (nor VTK): other commands never load them.
file(GET_RUNTIME_DEPENDENCIES EXECUTABLES "${prefix}/bin/placewise"
     RESOLVED_DEPENDENCIES_VAR linked UNRESOLVED_DEPENDENCIES_VAR unresolved
     DIRECTORIES "${prefix}/${LIBDIR}")
foreach(library IN LISTS linked)
  if(library MATCHES "libpcl_|libvtk")
    message(FATAL_ERROR "the installed placewise links ${library}: every command would load it")
  endif()
endforeach()
# The agent calls the executor interface only: its library links no arm and no motion planning.
file(GLOB agent_library "${prefix}/${LIBDIR}/libplacewise_agent.so.*.*")
if(agent_library)
  file(GET_RUNTIME_DEPENDENCIES LIBRARIES ${agent_library}
       RESOLVED_DEPENDENCIES_VAR agent_linked UNRESOLVED_DEPENDENCIES_VAR agent_unresolved
       DIRECTORIES "${prefix}/${LIBDIR}")
  foreach(library IN LISTS agent_linked)
    if(library MATCHES "libplacewise_arm|libompl|libfcl|liborocos")
      message(FATAL_ERROR "libplacewise_agent links ${library}")
    endif()
  endforeach()
endif()
foreach(file IN ITEMS prompts/planner.txt robots/panda.urdf data/catalog.json
                      eval/suites/blind4.sha256)
  if(NOT EXISTS "${prefix}/share/placewise/${file}")
    message(FATAL_ERROR "share/placewise/${file} is not installed")
  endif()
endforeach()
# The Python module installed in the prefix imports and works from there.
if(PYTHON)
  execute_process(
    COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${prefix}/${LIBDIR}/python3/dist-packages"
            "${PYTHON}" -c "import placewise; s = placewise.Scene.load('${prefix}/share/placewise/scenes/fruits.json'); assert placewise.place(s, '025_mug', 'to the left of the plate').ok"
    WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the installed Python module does not import from the moved prefix")
  endif()
endif()
