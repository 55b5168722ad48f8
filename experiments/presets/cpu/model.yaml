# CPU preset: what every observation model of the bench and tiny presets shares (160 x 120
# images, ResNet-18 trunks), under the variant (experiments/models/<variant>.yaml) and this
# preset's settings of that variant (<variant>.yaml here, where present). floc plan composes
# them per run (experiments/runs.yaml) and sets dataset.path; by hand:
#   base: [experiments/presets/cpu/model.yaml, experiments/models/mono.yaml] + --set dataset.path=...
dataset:
  train_split: train
  val_split: val
  resolution_m_per_px: 0.01
images: {width: 160, height: 120, resize: false, max_roll_deg: 0, max_pitch_deg: 0}
model:
  source_frames: 3
  loss_shape_weight: 1.0
  mono:
    trunk: {depth: 18, dilate: [false, false, false], last_layer: 3}  # stride 16: 10 columns
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 128
    # F3Loc's position-code order matters only to load its released checkpoints; heads trained
    # here use the corrected order.
    position_code_quirk: false
  mv:
    trunk: {depth: 18, dilate: [false, false, false], last_layer: 1}  # stride 4: 40 columns
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 64
optim: {lr: 0.001, weight_decay: 0.0, lr_schedule: constant}  # Adam 1e-3, as the reference
train: {epochs: 6, batch_size: 8, threads: 0, data_threads: 2, seed: 0, log_every: 20, val_recall: true}
localization: {}
