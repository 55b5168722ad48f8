# Ours_s, paper setting: F3Loc_s from the room style encoder, 100 epochs (paper).
base: mono_paper.yaml
method: Ours_s
model: {trunk_init: runs/paper/pretrain/room_style/encoder.pt}
train: {epochs: 100}
