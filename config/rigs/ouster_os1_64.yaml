# An Ouster OS1-64 as a LiDAR-only rig preset (issue #16): the OS1 (45 deg vertical field of view, up to 120 m), 64 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.5-120 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-1-64-U02 (64 beams,
# -21.41 to 21.02 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (ouster_ros/metadata/os1_64.json, commit 92fb3ac), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os1_64
lidar:
  rings: 64
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -21.41
  vertical_fov_max_deg: 21.02
  vertical_angles_deg: [-21.41, -20.8, -20.19, -19.57, -18.95, -18.32, -17.69, -17.06, -16.41, -15.76, -15.09, -14.45, -13.78, -13.12, -12.45, -11.76, -11.09, -10.42, -9.73, -9.04, -8.34, -7.66, -6.95, -6.27, -5.57, -4.85, -4.17, -3.46, -2.76, -2.06, -1.34, -0.65, 0.06, 0.77, 1.48, 2.19, 2.9, 3.59, 4.3, 4.99, 5.69, 6.38, 7.09, 7.77, 8.48, 9.18, 9.87, 10.55, 11.24, 11.9, 12.6, 13.26, 13.94, 14.6, 15.27, 15.91, 16.58, 17.21, 17.86, 18.5, 19.15, 19.76, 20.39, 21.02]
  min_range_m: 0.5
  max_range_m: 120
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
