# Table 5 row on the CPU preset: Ours_s fine-tuning from experiments/pretrain/neither_cpu.yaml.
base: ours_s_cpu.yaml
method: "Ours_s (no cleaning, no refinement)"
model: {trunk_init: runs/bench/pretrain/neither/encoder.pt}
