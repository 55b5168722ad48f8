# Preset "paper": the paper's settings (ResNet-50, 640 x 480, epochs as in the paper). Needs the
# real data: DATA_DIR must hold gibson_f, gibson_g, gibson_t (and episodes/ for the
# pre-training, collected from the training scenes), e.g. scripts/reproduce.sh --preset paper
# --data /datasets/gibson. Without --data it generates experiments/data/paper.yaml instead.
DATA_CONFIG=experiments/data/paper.yaml
PRESET_DIR=experiments/presets/paper
PRETRAIN_SET=()
TRAIN_SET=()
TRACK_SET=()
SEEDS=3  # training seeds per learned row (reproduce.sh --seeds overrides)
