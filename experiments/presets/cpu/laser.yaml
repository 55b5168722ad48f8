# CPU preset, LASER baseline (experiments/baselines/laser.yaml): ResNet-18, D = 64, at most 6
# epochs over the single views of the training floors with early stopping, at most 1,024 points
# per floor (LASER: 2,048): a training step at 2 threads is about 0.3 s (floc bench-models).
model: {max_points: 1024}
train: {epochs: 6}
