# The report's point map: a sparse grid of cells of side L whose points merge within radius r.
# Links only core: the map never sees the world.
ceilsim_engine_module(NAME mapping
  SOURCES src/point_map_options.cpp src/critical_distance.cpp src/voxel_average.cpp
          src/surfel_map.cpp src/point_map.cpp
  DEPS ceilsim_core Eigen3::Eigen)
