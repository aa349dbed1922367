# The simulator's default rig with a 32-ring LiDAR in the vertical layout of a Velodyne HDL-32E
# (32 rings evenly over -30.67..+10.67 deg, 1.33 deg apart, from Velodyne's HDL-32E datasheet;
# 1800 columns at 10 Hz; 100 m range). Same IMU and cameras as sim_default.
# For issue #16: the LIO on sparse LiDARs (ci test LioCiSparseLidar).
name: sim_hdl32
imu:
  rate_hz: 200.0
  acc_noise_density: 2.0e-3
  gyro_noise_density: 1.7e-4
  acc_random_walk: 3.0e-3
  gyro_random_walk: 2.0e-5
  gravity_mps2: 9.80665
  topic: /alphasense_driver_ros/imu
lidar:
  rings: 32
  columns: 1800
  rate_hz: 10.0
  vertical_fov_min_deg: -30.67
  vertical_fov_max_deg: 10.67
  min_range_m: 0.5
  max_range_m: 100.0
  T_imu_lidar:
    - [1, 0, 0, 0.0]
    - [0, 1, 0, 0.0]
    - [0, 0, 1, 0.10]
    - [0, 0, 0, 1]
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
cameras:
  - id: front
    model: pinhole_radtan
    intrinsics: [360.0, 360.0, 360.0, 270.0]
    distortion: [-0.05, 0.01, 0.0, 0.0]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [0, 0, 1, 0.08]
      - [-1, 0, 0, 0.0]
      - [0, -1, 0, 0.05]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam0
  - id: left
    model: pinhole_radtan
    intrinsics: [360.0, 360.0, 360.0, 270.0]
    distortion: [-0.05, 0.01, 0.0, 0.0]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [1, 0, 0, 0.0]
      - [0, 0, 1, 0.06]
      - [0, -1, 0, 0.05]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam4
  - id: right
    model: pinhole_radtan
    intrinsics: [360.0, 360.0, 360.0, 270.0]
    distortion: [-0.05, 0.01, 0.0, 0.0]
    width: 720
    height: 540
    rate_hz: 20.0
    T_imu_cam:
      - [-1, 0, 0, 0.0]
      - [0, 0, -1, -0.06]
      - [0, -1, 0, 0.05]
      - [0, 0, 0, 1]
    topic: /alphasense_driver_ros/cam3
