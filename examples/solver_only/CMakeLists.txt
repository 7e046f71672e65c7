# A C++-only project that uses the solver component alone: find_package finds the solver and
# what it links (constraints, scene, Eigen), nothing of perception, planning or rendering.
cmake_minimum_required(VERSION 3.22)
project(solver_only CXX)
find_package(placewise REQUIRED COMPONENTS solver)
add_executable(solve solve.cc)
target_link_libraries(solve PRIVATE placewise::solver)
