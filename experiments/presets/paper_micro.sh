# Preset "paper_micro": the paper preset's configs (ResNet-50 trunks, 640 x 480 images; the
# files of experiments/presets/paper, with model.trunk_init and encoder.init "": trunks from
# scratch, as no ImageNet file is here) on a micro set in the Gibson layout
# (experiments/data/paper_micro.yaml), each stage cut to a step or two by the overrides below.
# CI runs it on the data renamed to gibson_f / g / t, through --data, as a user with the real
# data runs --preset paper. Its numbers mean nothing.
DATA_CONFIG=experiments/data/paper_micro.yaml
PRESET_DIR=experiments/presets/paper_micro
PRETRAIN_SET=(--set clustering.min_cluster_size=3 --set train.epochs=1 --set train.batch_size=8
              --set train.steps_per_epoch=2 --set train.embed_batch=32)
TRAIN_SET=(--set train.epochs=1 --set dataset.max_train_samples=2 --set dataset.max_val_samples=1
           --set train.batch_size=1 --set train.val_recall=false --set train.data_threads=1)
TRACK_SET=(--traj-len 20 --max-scenes 1)
PFNET_SET=(--set train.epochs=1 --set dataset.max_train_chunks=2 --set dataset.max_val_chunks=1
           --set train.batch_size=1 --set filter.particles=100)
LASER_SET=(--set train.epochs=1 --set dataset.max_train_images=2 --set dataset.max_val_images=1
           --set train.negatives=4 --set train.refine_poses=2 --set model.max_points=256)
SEEDS=1
