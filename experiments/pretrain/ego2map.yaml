# Table 6, Ego2-Map-style (Hong et al., ICCV 2023; no public code): each image is aligned
# (InfoNCE, both directions) with the egocentric top-down map around its capture pose: a 6.4 m
# window (32 x 32 cells of 0.2 m) of the floor's class raster (semantics.png: walls, floor, each
# furniture kind; `floc synth semantics` writes it from the layouts), centred on the capture and
# turned to its heading, through a small CNN map branch. A flipped image reads the mirrored
# window. Same images (cleaned), encoder and budget as room_style.yaml; the clustering is
# computed for the log only. ego2map.maps (the folder of <scene>/semantics.png and map.png) is
# set by floc plan. No reinforcement learning, no language.
method: ego2map
images: {min_crop_scale: 0.6, color_jitter: 0.4}
ego2map:
  tau: 0.1
  projection_dim: 128
  resolution_m_per_px: 0.01
  cells: 32
  cell_m: 0.2
  channels: 32
