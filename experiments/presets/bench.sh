# Preset "bench": the whole set on this 2-core machine (the CPU preset, experiments/presets/cpu, as it is).
DATA_CONFIG=experiments/data/bench.yaml
PRESET_DIR=experiments/presets/cpu
PRETRAIN_SET=()
TRAIN_SET=()
TRACK_SET=()
SEEDS=3  # training seeds per learned row (reproduce.sh --seeds overrides)
ARCHIVE=docs/results/bench/run  # results and summaries kept in the repository (reproduce.sh --archive)
