# Ours_s, paper setting: F3Loc_s from the room style encoder, with F3Loc_s's budget (100
# epochs as the paper).
base: mono_paper.yaml
method: Ours_s
model: {trunk_init: runs/paper/pretrain/room_style/encoder.pt}
