# CI-sized room style pre-training on the tiny synthetic preset (experiments/data/tiny.yaml):
# runs in about a minute on 2 cores.
base: room_style_cpu.yaml
data:
  episodes: runs/tiny/data/episodes
  split_file: runs/tiny/data/synth_f/split.yaml
images: {width: 32, height: 32}
clustering: {min_cluster_size: 3}
train: {epochs: 3, batch_size: 32, steps_per_epoch: 8}
