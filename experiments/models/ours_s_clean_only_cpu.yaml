# Table 5 row on the CPU preset: Ours_s fine-tuning from experiments/pretrain/clean_only_cpu.yaml.
base: ours_s_cpu.yaml
method: "Ours_s (cleaning, no refinement)"
model: {trunk_init: runs/bench/pretrain/clean_only/encoder.pt}
