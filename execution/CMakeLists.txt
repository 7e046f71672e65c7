# What carries out a pick or a place: the interface the agent's tools call, and the immediate
# executor (no robot). The arm implements the same interface (arm::MotionExecutor).
placewise_module(execution
  SOURCES executor.cc
  HEADERS executor.h
  DEPENDS placewise::scene Eigen3::Eigen)
