# Ours_f, paper setting: the selector on the frozen Ours_s and Ours_m; the budget of F3Loc_f
# (comp_paper.yaml, 20 epochs as the paper).
base: comp_paper.yaml
method: Ours_f
model:
  mono_checkpoint: runs/paper/models/ours_s/best.pt
  mv_checkpoint: runs/paper/models/ours_m/best.pt
