# The LiDAR map: ikd-Tree, the static kd-tree baseline (PCL, in kd_tree_map.cpp only), the
# local-map cube. PCL is private: no PCL header is visible to users of emvlio_map.
emvlio_add_library(emvlio_map
  SOURCES ikd_node.cpp ikd_rebuild_worker.cpp ikd_tree.cpp ikd_tree_check.cpp ikd_tree_insert.cpp ikd_tree_rebuild.cpp
          ikd_tree_search.cpp kd_tree_map.cpp local_map.cpp map_factory.cpp voxel_index.cpp
  PUBLIC emvlio_common Threads::Threads
  PRIVATE pcl_common pcl_kdtree)
