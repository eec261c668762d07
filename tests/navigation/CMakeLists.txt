ceilsim_test(NAME navigation_tests
  SOURCES occupancy_grid_test.cpp frontier_test.cpp astar_test.cpp grid_growth_test.cpp
    ray_vote_test.cpp
  DEPS ceilsim_navigation)
ceilsim_test(NAME explore_tests
  SOURCES explore_test.cpp coverage_test.cpp explore_scale_test.cpp
  DEPS ceilsim_explore)
ceilsim_test(NAME explore_lost_tests SOURCES explore_lost_test.cpp DEPS ceilsim_explore)
ceilsim_test(NAME explore_cli_tests SOURCES explore_cli_test.cpp DEPS ceilsim_core)
add_dependencies(explore_cli_tests ceilsim)
ceilsim_test(NAME tour_tests SOURCES tour_planner_test.cpp DEPS ceilsim_explore)
ceilsim_test(NAME corpus_cli_tests SOURCES corpus_cli_test.cpp DEPS ceilsim_core)
add_dependencies(corpus_cli_tests ceilsim)
