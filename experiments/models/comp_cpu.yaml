# F3Loc_f on the CPU preset: the selector only, both branches frozen (trained runs named below).
base: base_cpu.yaml
model:
  type: comp
  mono_checkpoint: runs/bench/models/f3loc_s/best.pt
  mv_checkpoint: runs/bench/models/f3loc_m/best.pt
train: {epochs: 2, batch_size: 8}
