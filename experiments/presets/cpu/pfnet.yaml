# CPU preset, PF-net baseline (experiments/baselines/pfnet.yaml): PF-net's own schedule, 12
# epochs, with early stopping on the validation loss not before epoch 10 (min_epochs, as every
# learned row of the CPU preset: with patience 2 alone, two of three seeds stopped after 3
# epochs keeping epoch 0, at the uniform-weights loss); K = 1000 particles at evaluation.
train: {epochs: 12, min_epochs: 10}
