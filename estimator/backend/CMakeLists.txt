# Ceres stays in fixed_lag_smoother.cpp and reprojection_factor.cpp (and the factor headers
# they include).
emvlio_add_library(emvlio_backend
  SOURCES fixed_lag_smoother.cpp reprojection_factor.cpp keyframe_policy.cpp
  PUBLIC emvlio_common emvlio_imu
  PRIVATE Ceres::ceres)
