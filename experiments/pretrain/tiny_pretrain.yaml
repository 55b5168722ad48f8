# CI-sized room style pre-training on the tiny synthetic preset (experiments/data/tiny.yaml):
# about a minute on 2 cores. Pass --set data.episodes=<run>/data/episodes and
# --set data.split_file=<run>/data/synth_f/split.yaml.
base: [../presets/cpu/pretrain.yaml, room_style.yaml]
images: {width: 32, height: 32}
clustering: {min_cluster_size: 3}
train: {epochs: 3, batch_size: 32, steps_per_epoch: 8}
