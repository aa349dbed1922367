# An Ouster OS1-128 as a LiDAR-only rig preset (issue #16): the OS1 (45 deg vertical field of view, up to 120 m), 128 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.5-120 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-1-128 (128 beams,
# -21.82 to 20.95 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (tests/pcaps/OS-1-128_v2.3.0_1024x10.json, commit bdcfa68), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os1_128
lidar:
  rings: 128
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -21.82
  vertical_fov_max_deg: 20.95
  vertical_angles_deg: [-21.82, -21.54, -21.22, -20.92, -20.57, -20.27, -19.99, -19.67, -19.32, -19.02, -18.72, -18.39, -18.06, -17.74, -17.44, -17.11, -16.76, -16.45, -16.12, -15.79, -15.46, -15.11, -14.79, -14.48, -14.12, -13.8, -13.46, -13.15, -12.78, -12.46, -12.12, -11.78, -11.43, -11.09, -10.76, -10.42, -10.07, -9.71, -9.38, -9.05, -8.69, -8.35, -8.01, -7.67, -7.3, -6.97, -6.61, -6.27, -5.9, -5.57, -5.22, -4.86, -4.5, -4.15, -3.81, -3.46, -3.11, -2.75, -2.4, -2.07, -1.7, -1.35, -0.99, -0.64, -0.28, 0.07, 0.41, 0.78, 1.12, 1.47, 1.82, 2.17, 2.53, 2.88, 3.24, 3.58, 3.93, 4.29, 4.64, 4.98, 5.34, 5.7, 6.04, 6.39, 6.74, 7.08, 7.43, 7.78, 8.11, 8.47, 8.81, 9.15, 9.51, 9.84, 10.18, 10.54, 10.87, 11.2, 11.55, 11.9, 12.22, 12.57, 12.91, 13.25, 13.57, 13.9, 14.23, 14.57, 14.9, 15.23, 15.56, 15.89, 16.2, 16.53, 16.86, 17.19, 17.5, 17.82, 18.14, 18.47, 18.76, 19.11, 19.41, 19.73, 20.03, 20.36, 20.67, 20.95]
  min_range_m: 0.5
  max_range_m: 120
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
