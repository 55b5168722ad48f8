# SimCLR (Table 6) at the paper's settings: room_style_paper.yaml's data, encoder and epochs.
base: room_style_paper.yaml
method: simclr
images: {min_crop_scale: 0.4, color_jitter: 0.4}
loss: {tau: 0.2, projection_dim: 128}
