# Ours_f, paper setting: the selector on the frozen Ours_s and Ours_m, 20 epochs (paper).
base: comp_paper.yaml
method: Ours_f
model:
  mono_checkpoint: runs/paper/models/ours_s/best.pt
  mv_checkpoint: runs/paper/models/ours_m/best.pt
train: {epochs: 20}
