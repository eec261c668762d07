ceilsim_test(NAME core_tests SOURCES pose_test.cpp intrinsics_test.cpp io_test.cpp random_test.cpp
  atomic_file_test.cpp canvas_test.cpp parallel_chunks_test.cpp
  DEPS ceilsim_core)
# ReadPly on files in every PLY format, written byte by byte by the test.
ceilsim_test(NAME ply_tests SOURCES ply_test.cpp DEPS ceilsim_core)
