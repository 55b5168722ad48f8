# Table 5 row on the CPU preset: Ours_s fine-tuning from experiments/pretrain/refine_only_cpu.yaml.
base: ours_s_cpu.yaml
method: "Ours_s (refinement, no cleaning)"
model: {trunk_init: runs/bench/pretrain/refine_only/encoder.pt}
