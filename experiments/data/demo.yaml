# The demo's synthetic set (scripts/demo.sh): the bench's floors and camera, fewer of them, so
# that the whole method runs within 10 minutes on 2 cores and still learns something: 14 floors
# (8 train / 2 val / 4 test), synth_f and synth_g 40 chunks of 4 views per floor (160 test
# frames each), synth_t one 300-frame trajectory per test floor, up to 40 navigation episodes
# per training floor with 4 headings at both ends (the pre-training images). No Structured3D set.
seed: 0
threads: 0
scenes: {train: 8, val: 2, test: 4}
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
synth_t: {frames: 300, splits: [test]}
synth_s3d: {enabled: false}
episodes:
  per_scene: 40
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
