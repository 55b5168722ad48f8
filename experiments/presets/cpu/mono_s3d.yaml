# CPU preset on the Structured3D layout: synth_s3d's 160 x 90 frames.
images: {width: 160, height: 90}
# synth_s3d's training split holds 480 frames, an eighth of the 3,840 views a synth_f epoch
# trains on, so its epochs, learning-rate steps and stopping rule are 8 times model.yaml's: a
# Table 3 row sees as many samples, at each learning rate, as a Table 1 row. At model.yaml's
# epochs (bench, seed 2) the three rows stopped after 10 epochs (600 steps) with a training loss
# of 0.70-0.78 against 0.12 on synth_f, L1 0.68-0.77 m on the test split.
optim: {lr_step_epochs: 32}
# The kept checkpoint is the one of best val loss, not of best val recall at 1 m: the split's
# 80 val frames put a recall near 5 % at 4 frames, and at seed 2 that rule kept epoch 8 of 88
# (val loss 0.80 against the best, 0.67 at epoch 72; test L1 0.79 m).
train: {epochs: 128, patience: 16, min_epochs: 80, val_recall: false}
