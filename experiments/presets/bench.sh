# Preset "bench": the whole set on this 2-core machine (the CPU preset, experiments/presets/cpu, as it is).
DATA_CONFIG=experiments/data/bench.yaml
PRESET_DIR=experiments/presets/cpu
SEEDS=3  # training seeds per learned row (reproduce.sh --seeds overrides)
ARCHIVE=docs/results/bench/run  # results and summaries kept in the repository (reproduce.sh --archive)
# synth_s3d trains on 480 frames (24 floors x 20): the baselines' Table 3 runs get as many
# training steps at each learning rate as their synth_f runs, as the observation models do
# (presets/cpu/mono_s3d.yaml): LASER 60 steps per epoch against 480 (8x the epochs and patience),
# PF-net 20 against 40 (2x the epochs, decay steps and patience).
LASER_S3D_SET=(--set train.epochs=128 --set train.patience=16)
PFNET_S3D_SET=(--set train.epochs=24 --set train.lr_decay_epochs=8 --set train.patience=4)
HARD_TRACK_CONFIG=experiments/data/track_hard.yaml  # Table 2h: the hard tracking set (test floors only)
