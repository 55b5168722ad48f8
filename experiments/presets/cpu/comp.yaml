# CPU preset, fusion variant: only the selector trains (both branches are loaded), for 6 epochs
# of the same chunks (a small MLP: a few seconds of its own per epoch, the rest is the frozen
# branches' forward).
train: {epochs: 6, batch_size: 8}
