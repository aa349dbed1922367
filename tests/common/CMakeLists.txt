emvlio_add_test(emvlio_common_tests
  SOURCES lie_test.cpp shared_chunks_test.cpp time_test.cpp rig_test.cpp pose_table_test.cpp
  LIBS emvlio_common)
