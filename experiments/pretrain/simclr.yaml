# Table 6 alternative: SimCLR (two augmented views, NT-Xent, projection head) on the same images
# (cleaned), encoder and budget as room_style.yaml; the clustering is computed for the log only.
method: simclr
images: {min_crop_scale: 0.4, color_jitter: 0.4}
simclr: {tau: 0.2, projection_dim: 128}
