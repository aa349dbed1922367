# emvlio_vision: the camera models (Eigen only). OpenCV comes in with the visual front end.
emvlio_add_library(emvlio_vision
  SOURCES camera_model.cpp
  PUBLIC emvlio_common)
