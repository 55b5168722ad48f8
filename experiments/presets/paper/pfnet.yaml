# Paper preset, PF-net baseline (experiments/baselines/pfnet.yaml): PF-net's own settings (12
# epochs, K = 1000 at evaluation); Gibson maps at 0.01 m/px.
train: {epochs: 12, threads: 0}
