# Table 6 row at the paper's settings: single-frame fine-tuning from pretrain/depth_align_paper.yaml.
base: ours_s_paper.yaml
method: "DepthAlign_s"
model: {trunk_init: runs/paper/pretrain/depth_align/encoder.pt}
