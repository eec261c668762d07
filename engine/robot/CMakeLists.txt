# The robot's own side: its pose estimate and what it learns from odometry. Links only the
# core types: the robot cannot reach the world or its true pose (tests/structure checks it).
ceilsim_engine_module(NAME robot
  SOURCES src/robot.cpp src/odometry.cpp
  DEPS ceilsim_core)
