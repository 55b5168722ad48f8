# Table 6 row on the CPU preset: single-frame fine-tuning from the cross-modal (3DP-style)
# pre-training experiments/pretrain/depth_align_cpu.yaml; budget and seed of mono_cpu.yaml.
base: ours_s_cpu.yaml
method: "DepthAlign_s"
model: {trunk_init: runs/bench/pretrain/depth_align/encoder.pt}
