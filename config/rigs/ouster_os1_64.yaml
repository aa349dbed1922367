# An Ouster OS1-64 as a LiDAR-only rig preset (issue #16): the OS1 (45 deg vertical field of view, up to 120 m), 64 beams spread
# uniformly over +-22.5 deg (Ouster's uniform beam spacing), 1024 columns at 10 Hz, 0.5-120 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
name: ouster_os1_64
lidar:
  rings: 64
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -22.5
  vertical_fov_max_deg: 22.5
  min_range_m: 0.5
  max_range_m: 120
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
