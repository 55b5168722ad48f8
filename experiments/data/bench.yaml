# Synthetic benchmark sized for this 2-core machine: trains the CPU presets of the models and
# the room style pre-training within the reproduction budget. Counts (seed 0): 34 floors
# (24 train / 4 val / 6 test), synth_f and synth_g 40 chunks of 4 views per floor (5,440 images
# each), synth_t one 400-frame trajectory per test floor (2,400 images), synth_s3d 20 frames per
# floor, up to 40 navigation episodes per training floor with 4 headings at both ends.
seed: 0
threads: 0
scenes: {train: 24, val: 4, test: 6}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 5
  max_rooms: 10
  repetition: 0.5
camera: {width: 160, height: 120, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 40}
synth_g: {chunks_per_scene: 40}
synth_t: {frames: 400, splits: [test]}
synth_s3d: {enabled: true, frames_per_scene: 20, max_roll_pitch_deg: 5.0, camera: {width: 160, height: 90, fov_deg: 80, height_m: 1.5}}
episodes:
  per_scene: 40
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
