# Smoke-test size: a few steps on the tiny synthetic preset (tests and CI).
base: base_cpu.yaml
dataset: {path: runs/data/tiny/synth_f, max_train_samples: 8, max_val_samples: 4}
model: {type: mono}
train: {epochs: 2, batch_size: 4, log_every: 1, threads: 2}
