# Room style pre-training, paper setting: common_paper.yaml with the method of
# room_style_cpu.yaml (learnable lambda, gamma 1).
base: common_paper.yaml
method: room_style
room_style:
  tau: 0.05
  momentum: 0.2
  gamma: 1.0
  pairs_per_batch: 64
  style_hidden: 256
  instances_per_cluster: 4
  refinement: {lambda: learnable, max_lambda: 1.0}
