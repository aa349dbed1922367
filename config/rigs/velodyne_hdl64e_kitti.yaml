# A Velodyne HDL-64E as KITTI recorded it, as a LiDAR-only rig preset (issue #16). KITTI's
# clouds are x y z reflectance only: no ring and no time field, so both are derived
# (docs/FORMATS.md, "Clouds without ring or time"): the ring from the table below, the time
# from azimuth. The table is the HDL-64E's two laser blocks (datasheet: +2 to -24.8 deg): the
# upper 32 from -8.33 to +2.00 deg 1/3 deg apart, the lower 32 from -24.33 to -8.83 deg 1/2 deg
# apart (a unit's own calibration file differs by tenths of a degree). 2048 columns (~0.18 deg
# at 10 Hz), 120 m range. KITTI's poses are in the camera frame: add T_imu_lidar and the rest.
name: velodyne_hdl64e_kitti
lidar:
  rings: 64
  columns: 2048
  rate_hz: 10.0
  vertical_angles_deg: [
    -24.33, -23.83, -23.33, -22.83, -22.33, -21.83, -21.33, -20.83,
    -20.33, -19.83, -19.33, -18.83, -18.33, -17.83, -17.33, -16.83,
    -16.33, -15.83, -15.33, -14.83, -14.33, -13.83, -13.33, -12.83,
    -12.33, -11.83, -11.33, -10.83, -10.33, -9.83, -9.33, -8.83,
    -8.33, -8.00, -7.66, -7.33, -7.00, -6.66, -6.33, -6.00,
    -5.66, -5.33, -5.00, -4.66, -4.33, -4.00, -3.66, -3.33,
    -3.00, -2.66, -2.33, -2.00, -1.66, -1.33, -1.00, -0.66,
    -0.33, 0.00, 0.34, 0.67, 1.00, 1.34, 1.67, 2.00
  ]
  vertical_fov_min_deg: -24.33
  vertical_fov_max_deg: 2.0
  min_range_m: 2.5            # KITTI's car body is within ~2.5 m
  max_range_m: 120.0
  topic: /velodyne_points
  field_time: ""              # none: times from azimuth
  field_ring: ""              # none: rings from vertical_angles_deg
  field_intensity: intensity
