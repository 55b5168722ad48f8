# Ours_m, paper setting: the budget of F3Loc_m (mv_paper.yaml, 100 epochs as the paper).
base: mv_paper.yaml
method: Ours_m
model: {trunk_init: runs/paper/pretrain/room_style/encoder.pt}
