# Types shared by every module: poses, images, intrinsics, seeded randomness, file formats.
# Knows nothing of the world: the robot, map and localization link only this.
ceilsim_engine_module(NAME core
  SOURCES src/pose.cpp src/intrinsics.cpp src/pfm.cpp src/png16.cpp src/ply.cpp src/tum.cpp
          src/atomic_file.cpp src/cell_hash_table.cpp
  DEPS Eigen3::Eigen Threads::Threads)
target_include_directories(ceilsim_core PRIVATE /usr/include/stb)
target_link_libraries(ceilsim_core PRIVATE stb)
target_sources(ceilsim_core PRIVATE src/ply_reader.cpp)
target_sources(ceilsim_core PRIVATE src/image_limits.cpp)
target_sources(ceilsim_core PRIVATE src/canvas.cpp)
