# The hard tracking set of experiments/data/track_hard.yaml cut down for the tiny preset (CI):
# 2 test floors of 12-15 rooms with repeated geometry, a 120-frame trajectory each.
seed: 46
threads: 0
scenes: {train: 0, val: 0, test: 2}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 12
  max_rooms: 15
  repetition: 1.0
camera: {width: 160, height: 120, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 1}
synth_g: {chunks_per_scene: 1}
synth_t: {frames: 120, splits: [test]}
synth_s3d: {enabled: false}
episodes:
  per_scene: 1
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
