# Newer College multi-camera rig (NCD-Multi), a starting point assembled from public configs
# (see docs/DATASETS.md). Prefer the per-collection Kalibr files you downloaded.
# IMU frame = the Alphasense BMI085 (the paper's IMU), which is mounted z-down.
# T_imu_lidar and T_imu_groundtruth compose the published Alphasense->Ouster-IMU (Kalibr) and
# Ouster-IMU->LiDAR / ->base transforms, read as poses of the second frame in the first
# (the reading under which the base sits 9 cm below the LiDAR, as the dataset says).
name: ncd_multi
imu:
  rate_hz: 200.0
  acc_noise_density: 0.019
  gyro_noise_density: 0.019
  acc_random_walk: 0.0043
  gyro_random_walk: 0.000266
  gravity_mps2: 9.80665
  topic: /alphasense_driver_ros/imu
lidar:
  rings: 128
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -45.0
  vertical_fov_max_deg: 45.0
  min_range_m: 0.5
  max_range_m: 50.0
  T_imu_lidar:
    - [1.0, 0.0, 0.0, -0.037000]
    - [0.0, -1.0, 0.0, -0.008400]
    - [0.0, 0.0, -1.0, -0.025583]
    - [0, 0, 0, 1]
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
T_imu_groundtruth:
  - [1.0, 0.0, 0.0, -0.038000]
  - [0.0, -1.0, 0.0, -0.008400]
  - [0.0, 0.0, -1.0, 0.065103]
  - [0, 0, 0, 1]
cameras:
  # AS_C0, front (front-right of the stereo pair). Kalibr extrinsic and intrinsics.
  - id: cam0
    role: front
    model: pinhole_equidistant
    intrinsics: [352.779, 354.609, 359.035, 260.546]
    distortion: [-0.04217, -0.00413, 0.00179, -0.00063]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [0.00343916, -0.00100545, 0.99999358, 0.04922168]
      - [0.99997599, 0.00601977, -0.00343304, 0.04723672]
      - [-0.00601628, 0.99998138, 0.00102613, -0.00939957]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam0/compressed
  # AS_C3, side right. Extrinsic from the robot model; intrinsics not published: cam0's
  # (same lens family) as a placeholder.
  - id: cam3
    role: right
    model: pinhole_equidistant
    intrinsics: [352.779, 354.609, 359.035, 260.546]
    distortion: [-0.04217, -0.00413, 0.00179, -0.00063]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [-0.9999, 0.0061, 0.0082, -0.006]
      - [0.0082, -0.0017, 1.0, 0.062]
      - [0.0061, 1.0, 0.0017, -0.0105]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam3/compressed
  # AS_C4, side left. As cam3.
  - id: cam4
    role: left
    model: pinhole_equidistant
    intrinsics: [352.779, 354.609, 359.035, 260.546]
    distortion: [-0.04217, -0.00413, 0.00179, -0.00063]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [1.0, 0.0044, -0.0052, -0.00789]
      - [-0.0052, -0.0025, -1.0, -0.0772]
      - [-0.0044, 1.0, -0.0025, -0.01356]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam4/compressed
