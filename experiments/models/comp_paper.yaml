# F3Loc_f, paper setting: the selector on top of the trained mono and mv branches.
base: base_paper.yaml
model:
  type: comp
  mono_checkpoint: runs/paper/models/f3loc_s/best.pt
  mv_checkpoint: runs/paper/models/f3loc_m/best.pt
  trunk_init: ""
train: {epochs: 20, batch_size: 8}  # as Ours_f (paper): compared rows, same budget
