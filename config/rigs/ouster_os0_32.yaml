# An Ouster OS0-32 as a LiDAR-only rig preset (issue #16): the OS0 (90 deg vertical field of view, up to 50 m), 32 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.3-50 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-0-32-U1 (32 beams,
# -45.4 to 43.88 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (tests/pcaps/OS-0-32-U1_v2.2.0_1024x10.json, commit 9017b3f), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os0_32
lidar:
  rings: 32
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -45.4
  vertical_fov_max_deg: 43.88
  vertical_angles_deg: [-45.4, -42.38, -39.39, -36.43, -33.49, -30.58, -27.68, -24.79, -21.92, -19.06, -16.22, -13.38, -10.55, -7.72, -4.9, -2.09, 0.72, 3.55, 6.35, 9.17, 11.99, 14.81, 17.66, 20.51, 23.37, 26.25, 29.16, 32.06, 34.98, 37.94, 40.9, 43.88]
  min_range_m: 0.3
  max_range_m: 50
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
