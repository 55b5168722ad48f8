# Table 6, ECL-style (Chen et al., ACM MM 2024) without reinforcement learning
# (pretrain/methods/ecl.h; ../shared/docs/BASELINES.md, section 8): a window is the 4 captures of
# one position (the agent turning in place); its frame embeddings, concatenated through an MLP,
# are contrasted (InfoNCE, T 0.07) with a PointNet of the window's fused point cloud with
# ground-truth class ids, and an inverse-dynamics head tells "turned left" from "turned right"
# between consecutive headings; loss = CE + 0.2 InfoNCE, both reaching the encoder. Same images
# (cleaned), encoder and budget as room_style.yaml. Needs episodes/depth/ and episodes/classes/
# (reproduce.sh runs `floc synth targets`).
method: ecl
ecl:
  tau: 0.07
  nce_weight: 0.2
  projection_dim: 128
  hidden: 1024
  window: 4             # the capture headings per position (episodes.headings)
  points: 1024          # per window's cloud (ECL: 4,096)
  point_hidden: 128
  depth_step: 8
  classes: 32
