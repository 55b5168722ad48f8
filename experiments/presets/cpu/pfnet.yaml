# CPU preset, PF-net baseline (experiments/baselines/pfnet.yaml): PF-net's own schedule, 12
# epochs with early stopping on the validation loss; K = 1000 particles at evaluation.
train: {epochs: 12}
