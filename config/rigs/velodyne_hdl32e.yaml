# A Velodyne HDL-32E as a LiDAR-only rig preset (issue #16): 32 rings evenly over
# -30.67..+10.67 deg (1.33 deg apart); about 0.16 deg azimuth steps at 10 Hz: 2250 columns;
# 100 m range (Velodyne HDL-32E datasheet). Fields as the ROS velodyne_pointcloud driver writes
# them. Add your imu: and cameras: sections and T_imu_lidar for a full rig.
name: velodyne_hdl32e
lidar:
  rings: 32
  columns: 2250
  rate_hz: 10.0
  vertical_fov_min_deg: -30.67
  vertical_fov_max_deg: 10.67
  min_range_m: 0.5
  max_range_m: 100.0
  topic: /velodyne_points
  field_time: time            # velodyne_pointcloud's PointXYZIRT: float seconds since the scan start
  time_field_scale_to_ns: 1.0e9
  field_ring: ring
  field_intensity: intensity
