# The bench's floors (experiments/data/bench.yaml: same seed, same 40 floors and renderer) with
# four times the synth_f chunks per floor (160 instead of 40; the first 40 of each floor are the
# bench's), synth_f only. scripts/mv_diagnosis.sh trains the multi-view net on it: as many
# labelled reference views as F3Loc_s trains on (it labels all 4 views of each bench chunk).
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
synth_f: {chunks_per_scene: 160}
synth_g: {chunks_per_scene: 0}
synth_t: {splits: []}
synth_s3d: {enabled: false}
episodes: {per_scene: 0}
desdf: {orientations: 36, cell_size_m: 0.1, max_range_m: 10.0}
