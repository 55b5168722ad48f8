# PF-net (Karkus, Hsu, Lee, CoRL 2018), re-implemented (floc/baselines/pfnet; no code copied):
# `floc pfnet-train --config experiments/baselines/pfnet.yaml --set dataset.path=<set>_f --out DIR`
# then `floc pfnet-eval --config ... --checkpoint DIR/best.pt --dataset <set>_f|<set>_g|<set>_s3d`.
# PF-net's own settings (train.conf, eval-localization.conf) except where noted; the protocol
# choices the paper leaves open are ours and named here.
dataset:
  train_split: train
  val_split: val
  resolution_m_per_px: 0.01
model:
  patch_cells: 28   # 28 x 28 local map patch
  cell_m: 0.16      # PF-net: a 0.02 m map window-scaled 8x; a cell is a wall if any pixel is
  image_size: 56    # 56 x 56 RGB in [-1, 1]
train:
  epochs: 12        # PF-net: 12 epochs, lr x 0.5 every 4
  batch_size: 24
  particles: 30     # K in training
  init_std_m: 0.3   # "tracking" initialization around the first view's pose
  init_std_deg: 30
  lr: 0.0001        # RMSProp, decay 0.9, L2 4e-6
  lr_decay: 0.5
  lr_decay_epochs: 4
  weight_decay: 0.000004
  rmsprop_alpha: 0.9
  patience: 2       # ours: early stopping on the validation loss, as every learned row
  min_delta: 0.001  # ours: an epoch is 40 iterations here, and the val loss moves 0.1-1 % per
                    # epoch; at 0.01 the bench run stopped after 3 epochs (120 iterations) with
                    # its val loss above the images-ignored level (val_loss_uniform)
  seed: 0
  threads: 0
filter:
  particles: 1000       # K at evaluation, uniform over the free cells (ours: global init)
  resample_alpha: 1.0   # resampling after each view
  trans_std_m: 0.04     # transition noise between views (eval-localization.conf)
  rot_std_deg: 5
localization: {}        # scenes and the DESDF grid that scores the estimate, as every localizer
