placewise_test(arm_kinematics_tests
  SOURCES robot_model_test.cc kinematics_test.cc stands_test.cc
  LIBS placewise::arm)
placewise_test(arm_motion_tests
  SOURCES collision_test.cc motion_planner_test.cc
  LIBS placewise::arm)
placewise_test(arm_executor_tests
  SOURCES executor_test.cc
  LIBS placewise::arm placewise::agent placewise_testing)
