# CPU preset: what every observation model of the bench and tiny presets shares (160 x 120
# images, ResNet-18 trunks), under the variant (experiments/models/<variant>.yaml) and this
# preset's settings of that variant (<variant>.yaml here, where present). floc plan composes
# them per run (experiments/runs.yaml) and sets dataset.path. By hand, in a file of your own
# (paths in `base:` are relative to the file that holds them; this one from the repository root):
#   base: [experiments/presets/cpu/model.yaml, experiments/models/mono.yaml]
# then `floc train --config that.yaml --set dataset.path=...`.
dataset:
  train_split: train
  val_split: val
  resolution_m_per_px: 0.01
images: {width: 160, height: 120, resize: false, max_roll_deg: 0, max_pitch_deg: 0}
model:
  source_frames: 3
  loss_shape_weight: 1.0
  mono:
    # Stride 8: 20 columns (40 columns at stride 4 would leave layer1 alone; the oracle at 20
    # columns is in Table 1). Keeping layer3 and layer4 at stride 8 by dilation costs 7.2 times
    # this trunk's training step; the deep overlay (deep.yaml) keeps them at stride 16.
    trunk: {depth: 18, dilate: [false, false, false], last_layer: 2}
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 128
    # F3Loc's position-code order matters only to load its released checkpoints; heads trained
    # here use the corrected order.
    position_code_quirk: false
  mv:
    # Stride 8 (20 columns, as the single-frame net): layer2's features give the cost volume
    # something to match. At stride 4 (40 columns: a layer1 trunk, or layer2 dilated) the net is
    # no better on the bench (docs/results/bench/mv_diagnosis.md).
    trunk: {depth: 18, dilate: [false, false, false], last_layer: 2}
    depth: {d_min: 0.1, d_max: 15.0, d_hyp: -0.2, num_hypotheses: 128}
    feature_channels: 64
# Adam 1e-3 as the reference, divided by 10 every 4 epochs. Measured on the bench's synth_f
# (F3Loc_s, seed 0): after 7 epochs constant 1e-3 had a val loss of 0.181, one drop to 1e-4
# after epoch 5 gave 0.145, still falling 4 % per epoch at epoch 9. The second drop (after
# epoch 8) is there to let a row settle; each run's summary.json says whether it did. Every row
# stops after `patience` epochs without a 1 % val-loss gain, and a row still gaining at its last
# epoch reads "(not converged)" in the tables. The cap is 16 epochs: at 12, Ours_s and its
# no-cleaning/no-refinement ablation still gained 1.2 % / 2.2 % at epoch 12 (bench, seed 0); the
# step schedule does not depend on the cap, so a row that stopped before 12 trains the same.
optim: {lr: 0.001, weight_decay: 0.0, lr_schedule: step, lr_step_epochs: 4, lr_gamma: 0.1}
# No early stop before epoch 10 (after the second drop): at 1e-3 the multi-view net's val loss
# moves by more than 10 % from epoch to epoch, which patience alone read as a plateau.
train: {epochs: 16, patience: 2, min_delta: 0.01, min_epochs: 10, batch_size: 8, threads: 0,
        data_threads: 2, seed: 0, log_every: 20, val_recall: true}
localization: {}
