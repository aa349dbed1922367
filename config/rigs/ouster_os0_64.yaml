# An Ouster OS0-64 as a LiDAR-only rig preset (issue #16): the OS0 (90 deg vertical field of view, up to 50 m), 64 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.3-50 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-0-64-U13 (64 beams,
# -45.46 to 45.85 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (ouster_ros/metadata/os0_64.json, commit 92fb3ac), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os0_64
lidar:
  rings: 64
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -45.46
  vertical_fov_max_deg: 45.85
  vertical_angles_deg: [-45.46, -44.28, -42.43, -41.23, -39.43, -38.25, -36.47, -35.27, -33.54, -32.33, -30.63, -29.41, -27.73, -26.51, -24.85, -23.61, -21.97, -20.73, -19.11, -17.86, -16.26, -15.0, -13.42, -12.15, -10.61, -9.3, -7.78, -6.47, -4.96, -3.64, -2.15, -0.81, 0.66, 2.02, 3.47, 4.85, 6.28, 7.7, 9.1, 10.55, 11.92, 13.41, 14.77, 16.28, 17.62, 19.17, 20.49, 22.07, 23.38, 24.97, 26.28, 27.92, 29.2, 30.85, 32.14, 33.81, 35.09, 36.81, 38.06, 39.8, 41.05, 42.82, 44.07, 45.85]
  min_range_m: 0.3
  max_range_m: 50
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
