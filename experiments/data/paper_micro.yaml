# Micro set at the paper's image sizes (the paper_micro preset: CI's smoke run of the paper's
# configs): 640 x 480 Gibson-layout frames with F_W = 3/8 and Structured3D-like 640 x 360 frames,
# a few small floors, a few chunks each.
seed: 0
threads: 0
scenes: {train: 2, val: 1, test: 1}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 4
  max_rooms: 5
  repetition: 0.5
camera: {width: 640, height: 480, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 3}
synth_g: {chunks_per_scene: 3}
synth_t: {frames: 40, splits: [test]}
synth_s3d: {enabled: true, frames_per_scene: 3, max_roll_pitch_deg: 5.0, camera: {width: 640, height: 360, fov_deg: 80, height_m: 1.5}}
episodes:
  per_scene: 6
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 224, height: 224, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
