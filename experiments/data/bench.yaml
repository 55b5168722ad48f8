# Synthetic benchmark sized for this 2-core machine: trains the CPU presets of the models and
# the room style pre-training within the reproduction budget. Counts (seed 0): 40 floors
# (24 train / 4 val / 12 test), synth_f and synth_g 40 chunks of 4 views per floor (6,400 images
# each; 480 test frames), synth_t one 1,700-frame trajectory per test floor (20,400 images: 17
# pieces of 100 frames each, 204 pieces over 12 floors), synth_s3d 20 frames per floor, up to 40
# navigation episodes per training floor with 4 headings at both ends. Each floor is generated
# from (seed, its index) alone, so the 6 test floors added to the first 34 (scene_00034-39) left
# the training and validation floors, and the models trained on them, unchanged.
seed: 0
threads: 0
scenes: {train: 24, val: 4, test: 12}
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
synth_t: {frames: 1700, splits: [test]}
synth_s3d: {enabled: true, frames_per_scene: 20, max_roll_pitch_deg: 5.0, camera: {width: 160, height: 90, fov_deg: 80, height_m: 1.5}}
episodes:
  per_scene: 40
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
