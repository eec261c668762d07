ceilsim_test(NAME robot_tests SOURCES odometry_test.cpp DEPS ceilsim_robot)
