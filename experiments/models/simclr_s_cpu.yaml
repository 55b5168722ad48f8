# Table 6 row on the CPU preset: Ours_s fine-tuning from experiments/pretrain/simclr_cpu.yaml.
base: ours_s_cpu.yaml
method: "SimCLR_s"
model: {trunk_init: runs/bench/pretrain/simclr/encoder.pt}
