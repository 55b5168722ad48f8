# Preset "bench": the whole set on this 2-core machine in under 2 hours (CPU configs as they are).
DATA_CONFIG=experiments/data/bench.yaml
SUFFIX=_cpu
PRETRAIN_SET=()
TRAIN_SET=()
TRACK_SET=()
