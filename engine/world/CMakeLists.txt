# The world: wall grid, floor height map, voxel objects, loaders and the built-in default world.
ceilsim_engine_module(NAME world
  SOURCES src/world.cpp
  DEPS ceilsim_core)
