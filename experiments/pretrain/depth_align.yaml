# Table 6 cross-modal alternative in the spirit of 3DP: each image is aligned (InfoNCE, both
# directions) with the depth profile its camera sees, 32 planar column depths cast on the
# floorplan at the capture pose (captures.csv x, y, yaw; a depth sensor's reading in real data),
# through a small MLP depth branch. Same images (cleaned), encoder and budget as
# room_style.yaml; the clustering is computed for the log only. The crop / flip of each image is
# applied to its depth profile too. depth_align.maps (the folder of <scene>/map.png at
# resolution_m_per_px) is set by floc plan.
method: depth_align
images: {min_crop_scale: 0.6, color_jitter: 0.4}
depth_align:
  tau: 0.1
  projection_dim: 128
  resolution_m_per_px: 0.01
  columns: 32
  max_range_m: 15.0
