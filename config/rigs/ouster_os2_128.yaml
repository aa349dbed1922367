# An Ouster OS2-128 as a LiDAR-only rig preset (issue #16): the OS2 (22.5 deg vertical field of view, up to 240 m), 128 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.8-240 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-2-128 (128 beams,
# -11.09 to 10.76 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (tests/pcaps/OS-2-128-U1_v2.3.0_1024x10.json, commit 9017b3f), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os2_128
lidar:
  rings: 128
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -11.09
  vertical_fov_max_deg: 10.76
  vertical_angles_deg: [-11.09, -10.92, -10.75, -10.58, -10.41, -10.24, -10.07, -9.91, -9.74, -9.57, -9.4, -9.23, -9.06, -8.89, -8.72, -8.55, -8.38, -8.22, -8.04, -7.86, -7.69, -7.51, -7.35, -7.17, -7.0, -6.84, -6.66, -6.49, -6.32, -6.15, -5.96, -5.8, -5.64, -5.46, -5.28, -5.11, -4.94, -4.75, -4.58, -4.4, -4.25, -4.07, -3.9, -3.73, -3.55, -3.37, -3.19, -3.02, -2.85, -2.68, -2.5, -2.32, -2.16, -1.97, -1.81, -1.63, -1.45, -1.28, -1.11, -0.93, -0.76, -0.58, -0.42, -0.25, -0.05, 0.11, 0.29, 0.46, 0.63, 0.81, 0.98, 1.16, 1.32, 1.51, 1.69, 1.87, 2.03, 2.21, 2.37, 2.55, 2.72, 2.9, 3.07, 3.24, 3.43, 3.58, 3.76, 3.95, 4.11, 4.28, 4.46, 4.63, 4.81, 4.97, 5.14, 5.32, 5.5, 5.67, 5.83, 6.02, 6.18, 6.35, 6.53, 6.7, 6.86, 7.03, 7.21, 7.39, 7.55, 7.74, 7.9, 8.08, 8.23, 8.41, 8.57, 8.75, 8.91, 9.09, 9.24, 9.41, 9.57, 9.76, 9.93, 10.1, 10.24, 10.42, 10.58, 10.76]
  min_range_m: 0.8
  max_range_m: 240
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
