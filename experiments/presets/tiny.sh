# Preset "tiny": a CI smoke run of every stage in minutes (the CPU configs cut down by overrides).
DATA_CONFIG=experiments/data/tiny.yaml
PRESET_DIR=experiments/presets/cpu
PRETRAIN_SET=(--set images.width=32 --set images.height=32 --set clustering.min_cluster_size=3
              --set train.epochs=2 --set train.batch_size=32 --set train.steps_per_epoch=4)
TRAIN_SET=(--set train.epochs=1 --set dataset.max_train_samples=8 --set dataset.max_val_samples=4
           --set train.batch_size=4 --set train.val_recall=false)
TRACK_SET=(--traj-len 50 --max-scenes 1)
PFNET_SET=(--set train.epochs=1 --set dataset.max_train_chunks=8 --set dataset.max_val_chunks=4
           --set train.batch_size=4 --set filter.particles=100)
LASER_SET=(--set train.epochs=1 --set dataset.max_train_images=8 --set dataset.max_val_images=4
           --set train.negatives=6 --set train.refine_poses=2 --set model.max_points=256)
SEEDS=2  # two seeds: the seed runs (@1), the seed columns and the comparisons run in CI
HARD_TRACK_CONFIG=experiments/data/track_hard_tiny.yaml  # Table 2h, cut down
