# Camera models: round trips and Jacobians against numeric differentiation; OpenCV's
# projectPoints / fisheye::projectPoints as the oracle (OpenCV in the test only).
emvlio_add_test(emvlio_vision_tests
  SOURCES camera_model_test.cpp opencv_oracle_test.cpp
  LIBS emvlio_vision opencv_core opencv_calib3d)
