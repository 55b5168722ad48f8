# CPU preset: what every pre-training shares (Tables 5 and 6 compare them on the same images,
# encoder and budget), sized for a 2-core machine: ResNet-18 encoder at 64 x 64, cleaning on.
# Under a method config (experiments/pretrain/<name>.yaml, which adds `method:` and its
# section); floc plan composes them per run and sets data.episodes and data.split_file.
data:
  holdout_fraction: 0.1
images: {width: 64, height: 64, min_crop_scale: 0.6, flip: true, color_jitter: 0.0}
cleaning: {enabled: true, sigma: 0.5, k: 300, min_size: 20, min_segment_area: 0.01, min_segments: 3}
encoder:
  trunk: {depth: 18}
  init: ""            # e.g. ImageNet weights converted with scripts/export_torchvision_resnet.py
graph: {k: 10, min_similarity: 0.0}
clustering: {trials: 2, min_cluster_size: 4}
optim: {lr: 0.00035, weight_decay: 0.0005}
train: {epochs: 5, batch_size: 64, steps_per_epoch: 60, embed_batch: 256, threads: 0, seed: 0}
