# Navigation from the robot's own data: occupancy grid, clearance, frontiers, A*.
# Links only core, robot and mapping: the planner never sees the world.
ceilsim_engine_module(NAME navigation
  SOURCES src/occupancy_grid.cpp src/clearance.cpp src/frontier.cpp src/astar.cpp src/ray_vote.cpp
  DEPS ceilsim_core ceilsim_robot ceilsim_mapping)
