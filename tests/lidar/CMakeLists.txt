emvlio_add_test(emvlio_lidar_tests
  SOURCES deskew_test.cpp range_image_test.cpp noise_removal_test.cpp feature_extractor_test.cpp
  LIBS emvlio_lidar)
# The real OS0-128 frame needs the io reader and writes PNG pictures for docs/NOISE_REMOVAL.md.
emvlio_add_test(emvlio_lidar_real_tests
  SOURCES real_frame_test.cpp displaced_points_test.cpp
  LIBS emvlio_lidar emvlio_io PNG::PNG)
# Noise removal judged by an independent ground and facade fit on the real frame (issue #16).
emvlio_add_test(emvlio_lidar_structure_tests
  SOURCES noise_structure_test.cpp
  LIBS emvlio_lidar emvlio_io)
