# CPU preset, fusion variant: only the selector trains (both branches are loaded).
train: {epochs: 2, batch_size: 8}
