# Paper preset: what every observation model shares at the paper's settings (ResNet-50 trunks
# from ImageNet weights, 640 x 480 images, 100 epochs), under the variant and this preset's
# settings of it (<variant>.yaml here). floc plan composes them per run and sets dataset.path.
dataset:
  train_split: train
  val_split: val
  resolution_m_per_px: 0.01
images: {width: 640, height: 480, resize: false, max_roll_deg: 0, max_pitch_deg: 0}
model:
  source_frames: 3
  loss_shape_weight: 1.0
  mono:
    trunk: {depth: 50, dilate: [false, false, true], last_layer: 4}  # 40 columns
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 128
    position_code_quirk: false  # true only to load F3Loc's released checkpoints
  mv:
    trunk: {depth: 50, dilate: [false, false, false], last_layer: 1}  # 160 columns
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 64
  trunk_init: weights/resnet50_torchvision.pt  # scripts/export_torchvision_resnet.py
optim: {lr: 0.001, weight_decay: 0.0, lr_schedule: constant}
# 100 epochs (the paper and the reference) for every row, F3Loc and Ours alike: compared
# rows get the same budget (tests/configs_test.cpp checks it).
train: {epochs: 100, batch_size: 4, threads: 0, data_threads: 8, seed: 0, log_every: 100, val_recall: true}
localization: {}
