# Ours_f on the CPU preset: the selector on top of the frozen Ours_s and Ours_m.
base: comp_cpu.yaml
method: Ours_f
model:
  mono_checkpoint: runs/bench/models/ours_s/best.pt
  mv_checkpoint: runs/bench/models/ours_m/best.pt
