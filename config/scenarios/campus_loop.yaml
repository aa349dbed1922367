# The loop-closure scenario: a 4 x 3 block campus (40 m x 30 m blocks, 12 m streets, street
# centre lines at x = -104, -52, 0, 52, 104 and y = -63, -21, 21, 63). One big loop round the
# outer streets, counter-clockwise from the south-west crossing and back to it (the loop
# closes at about 373 s), then east along the first street again (a revisit in the same
# direction), north up the middle street (new) and east along the north street (a revisit in
# the opposite direction). About 1 km at 1.8 m/s.
name: campus_loop
description: 9 min, 1 km loop round a campus plus revisits in both directions
duration_s: 560.0
seed: 5
world:
  kind: campus
  seed: 21
  blocks_x: 4
  blocks_y: 3
  length_m: 40.0
  width_m: 30.0
  height_m: 20.0
  street_width_m: 12.0
trajectory:
  waypoints_xy: [-104.0, -63.0, 104.0, -63.0, 104.0, 63.0, -104.0, 63.0, -104.0, -63.0,
                 0.0, -63.0, 0.0, 63.0, 104.0, 63.0]
  closed_loop: false
  speed_mps: 1.8
  still_start_s: 2.0
  bounce_amplitude_m: 0.03
  pitch_amplitude_deg: 2.0
  roll_amplitude_deg: 2.0
  look_around_interval_s: 20.0
  look_around_angle_deg: 60.0
  max_angular_velocity_radps: 1.5
  max_acceleration_mps2: 10.0
