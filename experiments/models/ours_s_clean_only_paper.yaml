# Table 5 row at the paper's settings: Ours_s fine-tuning from pretrain/clean_only_paper.yaml.
base: ours_s_paper.yaml
method: "Ours_s (cleaning, no refinement)"
model: {trunk_init: runs/paper/pretrain/clean_only/encoder.pt}
