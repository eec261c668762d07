ceilsim_test(NAME mapping_test
  SOURCES point_map_test.cpp critical_distance_test.cpp cell_hash_table_test.cpp
          surfel_map_test.cpp
  DEPS ceilsim_mapping)
