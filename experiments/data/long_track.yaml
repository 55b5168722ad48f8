# One test floor with a 5,000-frame trajectory (the length of Gibson(t)'s longest sequence), for
# the tracking throughput of the filter: `floc track-oracle --set traj_len=5000` on its synth_t
# (docs/PERFORMANCE.md). Training floors are kept to the minimum the generator needs.
seed: 5
threads: 0
scenes: {train: 1, val: 1, test: 1}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 14
  max_rooms: 15
  repetition: 0.5
camera: {width: 160, height: 120, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 1}
synth_g: {chunks_per_scene: 1}
synth_t: {frames: 5000, splits: [test]}
synth_s3d: {enabled: false}
episodes:
  per_scene: 1
  robot_radius_m: 0.1
  headings: 4
  camera: {width: 128, height: 128, fov_deg: 90, height_m: 1.5}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
