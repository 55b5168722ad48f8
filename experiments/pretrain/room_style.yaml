# Room style pre-training (the paper's method): learnable lambda, cluster contrast with a
# centroid memory, the style network on balanced pairs. Composed over the preset's
# presets/<preset>/pretrain.yaml by floc plan (experiments/runs.yaml).
method: room_style
room_style:
  tau: 0.05
  momentum: 0.2
  gamma: 1.0
  pairs_per_batch: 64
  style_hidden: 256
  instances_per_cluster: 4
  refinement: {lambda: learnable, max_lambda: 1.0}  # learnable starts at lambda_init (default 0.5)
