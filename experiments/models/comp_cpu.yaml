# F3Loc_f on the CPU preset: the selector only, both branches frozen (trained runs named below).
base: base_cpu.yaml
model:
  type: comp
  mono_checkpoint: runs/bench/f3loc_s/best.pt
  mv_checkpoint: runs/bench/f3loc_m/best.pt
train: {epochs: 3, batch_size: 8}
