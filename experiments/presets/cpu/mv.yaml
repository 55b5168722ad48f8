# CPU preset, multi-view variant: a smaller batch (a sample holds 4 views). The epochs are the
# single-frame rows': each training image is seen as often (tests/configs_test.cpp).
# The kept checkpoint is the one of best val loss (early stopping is on val loss in every row):
# at the multi-view rows' level, val recall at 1 m on synth_f's 160 val frames moves by a few
# frames between epochs. With the recall rule, F3Loc_m at seed 2 (bench) kept epoch
# 3 of 10 (val recall 16.25 %, val L1 0.33 m), tied with epoch 7 (16.25 %, L1 0.21 m); by val
# loss it keeps epoch 10 (L1 0.21 m). 3DP_m kept epoch 5 of 11 (L1 0.31 m), by val loss epoch 11
# (0.28 m).
train: {batch_size: 4, val_recall: false}
