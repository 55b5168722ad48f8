# A tracking test set as hard for the oracle as Gibson(t) (Table 2's hard rows): 12 test floors
# of 12-15 rooms with fully repeated geometry (identical room sizes, mirrored rows, the same door
# position in every room), one 1,700-frame trajectory each (17 pieces of 100 frames: 204 pieces),
# walking between random goals, so it leaves and re-enters rooms. Floors from seed 46 alone:
# no floor of the bench (seed 0), whose trained models track here unchanged (same camera and
# image size). Only synth_t is used; the other sets are kept to the minimum the writer takes.
seed: 46
threads: 0
scenes: {train: 0, val: 0, test: 12}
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
synth_t: {frames: 1700, splits: [test]}
synth_s3d: {enabled: false}
episodes:
  per_scene: 1
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
