# Test floors for the room prior's repetition sweep: 12 new floors (another seed than the bench,
# so that none is a floor the bench's models trained on) in synth_f only, at the bench's size and
# camera. `layout.repetition` is set per run (0, 0.5, 1: scripts/room_prior_sweep.sh); the
# models stay those trained on the bench at 0.5.
base: bench.yaml
seed: 1000
scenes: {train: 0, val: 0, test: 12}
synth_g: {chunks_per_scene: 0}
synth_t: {splits: []}
synth_s3d: {enabled: false}
episodes: {per_scene: 0}
