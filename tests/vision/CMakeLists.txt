# Camera models: round trips and Jacobians against numeric differentiation; OpenCV's
# projectPoints / fisheye::projectPoints as the oracle (OpenCV in the test only).
emvlio_add_test(emvlio_vision_tests
  SOURCES camera_model_test.cpp opencv_oracle_test.cpp
  LIBS emvlio_vision opencv_core opencv_calib3d)
# The visual frontend on simulator frames with ground truth (rendered depth, true poses).
emvlio_add_test(emvlio_vision_frontend_sim_tests
  SOURCES tracker_sim_test.cpp frontend_sim_test.cpp
  LIBS emvlio_vision emvlio_sim
  LABELS integration)
# The frontend on real frames (EuRoC, the PJLab LiDAR-camera pair); skips without ../shared.
emvlio_add_test(emvlio_vision_frontend_real_tests
  SOURCES real_frontend_test.cpp
  LIBS emvlio_vision emvlio_io opencv_video opencv_imgcodecs opencv_core nlohmann_json::nlohmann_json)
emvlio_add_test(emvlio_vision_frontend_unit_tests
  SOURCES frontend_unit_test.cpp affine_anchor_test.cpp two_view_test.cpp
  LIBS emvlio_vision opencv_imgproc opencv_core)
