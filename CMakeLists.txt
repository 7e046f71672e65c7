cmake_minimum_required(VERSION 3.22)
# PCL's VTK configuration needs the C language (MPI), hence C as well as CXX.
project(placewise VERSION 0.1.0 DESCRIPTION "Tabletop commands to checked robot placements"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUILD_SHARED_LIBS "Build the placewise libraries shared (OFF: static)" ON)
option(PLACEWISE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PLACEWISE_BUILD_BENCH "Build the benchmarks in bench/" ON)

option(PLACEWISE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PLACEWISE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

set(PLACEWISE_WARNINGS -Wall -Wextra -Wpedantic)
# scripts/sanitize.sh: every placewise binary with ASan and UBSan; a finding stops the test.
if(PLACEWISE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=address,undefined)
endif()
# bench/fuzz: the libraries with libFuzzer's coverage instrumentation, the targets linked to it.
if(PLACEWISE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PLACEWISE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# PCL's CMake configuration links VTK, Qt and OpenNI into everything that uses PCL; only keep the
# libraries a binary really needs (the CLI starts in a fraction of the time).
add_link_options(LINKER:--as-needed)

include(GNUInstallDirs)
# An installed prefix can move: the binary finds the libraries beside it, by relative paths.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")
include(cmake/placewise_helpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
# CGAL links Boost statically when BUILD_SHARED_LIBS is OFF; Debian's static Boost is not
# position-independent, and the CLI's point-cloud plug-in is a shared module: always shared Boost.
set(CGAL_Boost_USE_STATIC_LIBS OFF CACHE BOOL "Link with static Boost libraries")
find_package(CGAL REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io filters sample_consensus segmentation search kdtree)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(scene)
add_subdirectory(execution)
add_subdirectory(constraints)
add_subdirectory(solver)
add_subdirectory(language)
add_subdirectory(render)
add_subdirectory(perception)
add_subdirectory(arm)
add_subdirectory(agent)
add_subdirectory(eval)
add_subdirectory(facade)
add_subdirectory(cli)
option(PLACEWISE_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(PLACEWISE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PLACEWISE_BUILD_TESTS OR PLACEWISE_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(PLACEWISE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLACEWISE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(PLACEWISE_FUZZ OR PLACEWISE_BUILD_BENCH)
  add_subdirectory(fuzz)
endif()

# The shipped data, found by an installed `placewise` relative to its prefix
# (<prefix>/share/placewise/scenes/fruits.json answers --scene scenes/fruits.json).
install(DIRECTORY scenes prompts DESTINATION ${CMAKE_INSTALL_DATADIR}/placewise)
install(DIRECTORY eval/suites DESTINATION ${CMAKE_INSTALL_DATADIR}/placewise/eval
        FILES_MATCHING PATTERN "*.json" PATTERN "*.sha256")
install(DIRECTORY arm/robots DESTINATION ${CMAKE_INSTALL_DATADIR}/placewise)
install(FILES scene/data/catalog.json scene/data/ycb_models.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/placewise/data)

# The package: one export set per component (placewise_<component>Targets.cmake); the
# configuration finds only what the requested components need (cmake/placewiseConfig.cmake.in).
include(CMakePackageConfigHelpers)
set(PLACEWISE_SHARED ${BUILD_SHARED_LIBS})
configure_package_config_file(cmake/placewiseConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/placewiseConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placewise)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/placewiseConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/placewiseConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/placewiseConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placewise)
