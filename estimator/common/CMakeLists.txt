emvlio_add_library(emvlio_common
  SOURCES lie.cpp pose_table.cpp rig.cpp time.cpp
  PUBLIC Eigen3::Eigen)
