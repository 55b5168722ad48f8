# The bench's floors and synth_f chunks (experiments/data/bench.yaml: same seed, same 40 floors,
# the same poses) rendered at 320 x 240 instead of 160 x 120, synth_f only. At stride 4 the
# multi-view net then has 80 columns (F3Loc: 160 at 640 x 480); scripts/mv_diagnosis.sh trains it
# there.
seed: 0
threads: 0
scenes: {train: 24, val: 4, test: 12}
resolution_m_per_px: 0.01
layout:
  kind: mixed
  min_rooms: 5
  max_rooms: 10
  repetition: 0.5
camera: {width: 320, height: 240, f_w: 0.375, height_m: 1.5}
noise_sigma: 2.0
synth_f: {chunks_per_scene: 40}
synth_g: {chunks_per_scene: 0}
synth_t: {splits: []}
synth_s3d: {enabled: false}
episodes: {per_scene: 0}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
