# SimCLR (Table 6) at the paper's settings: common_paper.yaml's data, encoder and epochs.
base: common_paper.yaml
method: simclr
images: {min_crop_scale: 0.4, color_jitter: 0.4}
simclr: {tau: 0.2, projection_dim: 128}
