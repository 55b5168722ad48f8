# Table 6, SPA-style (Zhu et al., ICLR 2025) without its semantic teacher
# (pretrain/methods/spa.h; ../shared/docs/BASELINES.md, section 9): a window is the 4 captures of
# one position; half of each image's 8 x 8 patches are blanked; dense features (encoder trunk +
# an FPN decoder to stride 4) are lifted into a voxel box around the position by projecting
# the voxel centres into the views (LSS-like, instead of SPA's deformable attention); a 3-D conv
# head gives density and colour; rays through the views' depth samples are volume-rendered to
# depth and colour: 10 RGB L1 + 1 depth L1 (SPA's weights; no RADIO teacher, no SDF terms).
# Same images (cleaned), encoder and budget as room_style.yaml. Needs episodes/depth/
# (reproduce.sh runs `floc synth targets`).
method: spa
spa:
  feature_dim: 32       # SPA: 64
  volume_hidden: 32
  window: 4             # the capture headings per position (episodes.headings)
  voxels_xy: 32         # 0.25 m cells over 8 m (SPA: 128 x 128 x 32)
  voxels_z: 8
  half_extent_m: 4.0
  up_min_m: -1.6        # camera frame: the floor is 1.5 m below the camera, the ceiling 1.2 m above
  up_max_m: 1.3
  rays: 128             # per view (SPA: 512)
  samples: 32           # per ray (SPA: 72 + 24 importance)
  near_m: 0.1
  density_scale: 10.0
  mask_ratio: 0.5       # SPA: 0.5
  mask_patch: 8         # 8 x 8 patches of a 64 x 64 image (SPA: 16 x 16 of 224 x 224)
  rgb_weight: 10.0
  depth_weight: 1.0
  depth_step: 4
