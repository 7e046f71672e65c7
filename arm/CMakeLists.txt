# The arm: URDF model (urdfdom), kinematics (orocos KDL), collisions (FCL), motion planning
# (OMPL), grasps and the executor. Debian's kdl_parser is not used (its CMake config pulls in
# ROS 1); the KDL chain is built from the urdfdom model.
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)

placewise_module(arm
  SOURCES collision.cc executor.cc grasps.cc kinematics.cc motion_planner.cc robot_model.cc
          shapes.cc stands.cc trajectory_io.cc
  HEADERS collision.h executor.h grasps.h kinematics.h motion_planner.h robot_model.h shapes.h
          stands.h trajectory_io.h
  DEPENDS placewise::execution placewise::scene Eigen3::Eigen
  # OMPL first: KDL's shared library carries its own copies of Eigen's templates, built
  # differently, and the first library loaded provides them to every other one; OMPL's own must
  # be the ones its planners use (BIT*'s informed sampler crashed on KDL's).
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json ${OMPL_LIBRARIES} fcl ${urdfdom_LIBRARIES}
                  ${orocos_kdl_LIBRARIES})
target_include_directories(placewise_arm SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS}
                           ${orocos_kdl_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
placewise_embed(TARGET placewise_arm NAMESPACE placewise::arm SYMBOL kPandaUrdf
                FILE robots/panda.urdf)
placewise_embed(TARGET placewise_arm NAMESPACE placewise::arm SYMBOL kMobilePandaUrdf
                FILE robots/mobile_panda.urdf)
