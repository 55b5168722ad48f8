# The bench's floors (experiments/data/bench.yaml: same seed, same 40 floors and renderer) with
# only synth_f, its views twice as far apart: each forward step 0.3-0.7 m instead of 0.15-0.35 m.
# scripts/mv_diagnosis.sh trains the multi-view net on it to see what a larger parallax gives the
# cost volume (the single-frame net sees one view at a time: the bench's F3Loc_s serves as is).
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
synth_f: {chunks_per_scene: 40, step_m: [0.3, 0.7]}
synth_g: {chunks_per_scene: 0}
synth_t: {splits: []}
synth_s3d: {enabled: false}
episodes: {per_scene: 0}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
