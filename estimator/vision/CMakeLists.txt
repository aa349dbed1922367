# emvlio_vision: the camera models (Eigen only), and the visual frontend on OpenCV (private:
# no OpenCV header is in a public header of this library).
emvlio_add_library(emvlio_vision
  SOURCES camera_model.cpp feature_tracker.cpp affine_anchor.cpp camera_health.cpp depth_association.cpp
    task_pool.cpp multi_camera_frontend.cpp two_view.cpp
  PUBLIC emvlio_common Threads::Threads
  PRIVATE opencv_video opencv_calib3d opencv_imgproc opencv_core)
