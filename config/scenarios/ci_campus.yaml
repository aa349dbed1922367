# One small loop in the campus for the loop-closure integration tests: round the first block
# of a 2 x 2 grid and back to the start, where the loop closes. Gentle hand-held motion.
name: ci_campus
description: 60 s loop round one campus block, back to the start
duration_s: 60.0
seed: 3
world:
  kind: campus
  seed: 11
  blocks_x: 2
  blocks_y: 2
  length_m: 22.0
  width_m: 14.0
  height_m: 18.0
  street_width_m: 10.0
trajectory:
  closed_loop: true
  speed_mps: 2.1
  still_start_s: 2.0
  bounce_amplitude_m: 0.02
  pitch_amplitude_deg: 1.5
  roll_amplitude_deg: 1.5
  max_angular_velocity_radps: 1.2
  max_acceleration_mps2: 8.0
