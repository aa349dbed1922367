# A Velodyne VLP-16 (Puck) as a LiDAR-only rig preset (issue #16): 16 rings evenly over
# -15..+15 deg, 2 deg apart; 0.2 deg azimuth steps at 10 Hz: 1800 columns; 100 m range
# (Velodyne VLP-16 datasheet). Fields as the ROS velodyne_pointcloud driver writes them. Add
# your imu: and cameras: sections and T_imu_lidar for a full rig.
name: velodyne_vlp16
lidar:
  rings: 16
  columns: 1800
  rate_hz: 10.0
  vertical_fov_min_deg: -15.0
  vertical_fov_max_deg: 15.0
  min_range_m: 0.5
  max_range_m: 100.0
  topic: /velodyne_points
  field_time: time            # velodyne_pointcloud's PointXYZIRT: float seconds since the scan start
  time_field_scale_to_ns: 1.0e9
  field_ring: ring
  field_intensity: intensity
