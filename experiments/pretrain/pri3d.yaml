# 3DP as its paper describes it (Chen et al., ACM MM 2025), built as Pri3D (Hou et al., ICCV
# 2021): 3DP's pre-training code and weights were never released (../shared/docs/BASELINES.md,
# section 5), and its abstract names Pri3D's two objectives. Pairs of captures of one floor that
# see the same surfaces (found from the captures' per-pixel depth and poses): a pixel-level
# InfoNCE over the pixels both views see (view invariance, T 0.4 as Pri3D), and a 2D-3D InfoNCE
# between each pixel and the PointNet feature of the point it sees in the pair's fused point
# cloud (the geometric prior). Dense features: the encoder's trunk + an FPN decoder to stride 4;
# only the encoder is kept. No crop or flip (correspondences are pixel-exact). Same images
# (cleaned), encoder and budget as room_style.yaml. Needs episodes/depth/ (reproduce.sh runs
# `floc synth targets`; a real data set needs a depth image per capture).
method: pri3d
pri3d:
  tau: 0.4
  feature_dim: 64
  matches: 128          # per pair (Pri3D: 1,024 at 240 x 320; a 64 x 64 image has 256 cells at stride 4)
  min_overlap: 0.2      # a partner sees at least 20 % of the capture's depth samples
  max_distance_m: 4.0
  tol_abs_m: 0.05       # depth agreement of a match: max(0.05 m, 5 %)
  tol_rel: 0.05
  depth_step: 4         # depth samples every 4 capture pixels
  point_weight: 1.0
  points: 256           # per pair's cloud, half from each view
  point_hidden: 128
