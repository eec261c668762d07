# landmark_eval: runs the landmark detectors over the default tour and scores them against the
# world's true corners (docs/landmarks.md "Benchmarks"). A program, not a test.
if(TARGET ceilsim_sim AND TARGET ceilsim_eval AND TARGET ceilsim_landmarks)
  add_executable(landmark_eval landmark_eval.cpp)
  target_link_libraries(landmark_eval PRIVATE ceilsim_landmarks ceilsim_eval ceilsim_sim
                        ceilsim_sensor ceilsim_world ceilsim_core)
  ceilsim_warnings(landmark_eval)
endif()
