# CI-sized synthetic benchmark: a few small floors, runs in seconds.
seed: 0
threads: 0
scenes: {train: 3, val: 1, test: 1}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 4
  max_rooms: 7
  repetition: 0.5
camera: {width: 160, height: 120, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 8}
synth_g: {chunks_per_scene: 8}
synth_t: {frames: 150, splits: [test]}
synth_s3d: {enabled: true, frames_per_scene: 6, max_roll_pitch_deg: 5.0, camera: {width: 160, height: 90, fov_deg: 80, height_m: 1.5}}
episodes:
  per_scene: 9
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
