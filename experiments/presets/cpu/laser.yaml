# CPU preset, LASER baseline (experiments/baselines/laser.yaml): ResNet-18, D = 64, at most 16
# epochs over the single views of the training floors (the cap of every observation model)
# with early stopping, at most 1,024 points per floor (LASER: 2,048): a training step at 2
# threads is about 0.3 s (floc bench-models). At a cap of 6 epochs, LASER had not converged on
# the bench (seed 0: val loss 1.186 / 1.176 / 1.173 over epochs 4-6, the last one still a 1 %
# gain on the best).
model: {max_points: 1024}
train: {epochs: 16}
