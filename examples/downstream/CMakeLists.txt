# A project that uses an installed placewise through find_package, as a user's code would.
cmake_minimum_required(VERSION 3.22)
project(placewise_downstream CXX)
find_package(placewise REQUIRED)
add_executable(place_mug place_mug.cc)
target_link_libraries(place_mug PRIVATE placewise::language placewise::solver)
add_executable(plan_bowl plan_bowl.cc)
target_link_libraries(plan_bowl PRIVATE placewise::agent)
