# Table 5 row at the paper's settings: Ours_s fine-tuning from pretrain/neither_paper.yaml.
base: ours_s_paper.yaml
method: "Ours_s (no cleaning, no refinement)"
model: {trunk_init: runs/paper/pretrain/neither/encoder.pt}
