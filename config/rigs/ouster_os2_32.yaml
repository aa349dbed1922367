# An Ouster OS2-32 as a LiDAR-only rig preset (issue #16): the OS2 (22.5 deg vertical field of view, up to 240 m), 32 beams at the
# elevations of a real unit's beam table (below), 1024 columns at 10 Hz, 0.8-240 m.
# Each unit's exact beam_altitude_angles are in its sensor metadata JSON: `emvlio rig
# import-ouster metadata.json --rig THIS --out RIG` puts them (lowest first) into
# lidar.vertical_angles_deg, with the columns and rate (a ring-less cloud is binned by them). Fields as the
# ouster-ros driver writes them. Add your imu: and cameras: sections and T_imu_lidar.
# Beam table (issue #16): the beam_altitude_angles of a real OS-2-32-U0 (32 beams,
# -10.48 to 10.87 deg) as its metadata JSON lists them, from Ouster's
# ouster-sdk repository (tests/pcaps/OS-2-32-U0_v2.0.0_1024x10.json, commit 16925d4), imported with `emvlio rig import-ouster`
# (lowest first); another unit's table differs by up to a few tenths of a degree: import yours.
name: ouster_os2_32
lidar:
  rings: 32
  columns: 1024
  rate_hz: 10.0
  vertical_fov_min_deg: -10.48
  vertical_fov_max_deg: 10.87
  vertical_angles_deg: [-10.48, -9.82, -9.14, -8.47, -7.77, -7.08, -6.4, -5.7, -5.02, -4.32, -3.61, -2.92, -2.22, -1.51, -0.83, -0.12, 0.56, 1.27, 1.96, 2.66, 3.35, 4.06, 4.76, 5.44, 6.14, 6.83, 7.52, 8.2, 8.88, 9.56, 10.24, 10.87]
  min_range_m: 0.8
  max_range_m: 240
  topic: /os_cloud_node/points
  field_time: t
  time_field_scale_to_ns: 1.0
  field_ring: ring
  field_intensity: intensity
