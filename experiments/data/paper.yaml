# Gibson-like counts and image sizes (the paper's setting; for bigger machines): 108 / 9 / 9
# floors, 640 x 480 images with F_W = 3/8 (106 deg FOV, as Gibson), Structured3D-like frames at
# 640 x 360 with an 80 deg FOV.
seed: 0
threads: 0
scenes: {train: 108, val: 9, test: 9}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 4
  max_rooms: 15
  repetition: 0.5
camera: {width: 640, height: 480, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 400}
synth_g: {chunks_per_scene: 400}
synth_t: {frames: 2000, splits: [test]}
synth_s3d: {enabled: true, frames_per_scene: 100, max_roll_pitch_deg: 5.0, camera: {width: 640, height: 360, fov_deg: 80, height_m: 1.5}}
episodes:
  per_scene: 200
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 224, height: 224, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
