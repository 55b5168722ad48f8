# Table 6, CRL-style (Du, Gan, Isola, ICCV 2021) without reinforcement learning: CRL learns a
# policy that moves to the views where its contrastive loss is highest; here the views are the
# rendered captures and the choice is loss-driven sampling: each batch is a quarter drawn by the
# cycle over the images, the rest with probability ~ exp(stored loss / 0.5), where an image's
# stored loss is its NT-Xent loss when it was last seen (unseen images first). The objective is
# SimCLR's (simclr.yaml: two augmented views, NT-Xent at tau 0.2). Same images (cleaned),
# encoder and budget as room_style.yaml.
method: crl
images: {min_crop_scale: 0.4, color_jitter: 0.4}
crl:
  tau: 0.2
  projection_dim: 128
  temperature: 0.5
  uniform_fraction: 0.25
