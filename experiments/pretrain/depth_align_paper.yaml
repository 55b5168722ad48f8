# The cross-modal (3DP-style) alternative at the paper's settings (common_paper.yaml's encoder,
# images and epochs). depth_align.maps: the folder of <scene>/map.png of the episodes' scenes,
# at the dataset's resolution (Gibson: 0.01 m).
base: common_paper.yaml
method: depth_align
images: {min_crop_scale: 0.6, color_jitter: 0.4}
depth_align:
  tau: 0.1
  projection_dim: 128
  maps: data/gibson/gibson_f
  resolution_m_per_px: 0.01
  columns: 32
  max_range_m: 15.0
