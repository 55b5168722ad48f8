# Ours_m, paper setting: 100 epochs (paper).
base: mv_paper.yaml
method: Ours_m
model: {trunk_init: runs/paper/pretrain/room_style/encoder.pt}
train: {epochs: 100}
