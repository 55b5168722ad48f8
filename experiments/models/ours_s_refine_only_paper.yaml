# Table 5 row at the paper's settings: Ours_s fine-tuning from pretrain/refine_only_paper.yaml.
base: ours_s_paper.yaml
method: "Ours_s (refinement, no cleaning)"
model: {trunk_init: runs/paper/pretrain/refine_only/encoder.pt}
