# Table 6 row at the paper's settings: single-frame fine-tuning from pretrain/simclr_paper.yaml.
base: ours_s_paper.yaml
method: "SimCLR_s"
model: {trunk_init: runs/paper/pretrain/simclr/encoder.pt}
