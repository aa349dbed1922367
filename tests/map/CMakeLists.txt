emvlio_add_test(emvlio_map_tests
  SOURCES ikd_tree_test.cpp ikd_tree_threads_test.cpp kd_tree_map_test.cpp local_map_test.cpp
          linkage_test.cpp voxel_index_test.cpp allocation_test.cpp node_pool_test.cpp
  LIBS emvlio_map)
