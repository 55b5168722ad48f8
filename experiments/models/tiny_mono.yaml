# Smoke-test size of the single-frame variant on the CPU preset (tests and CI): pass
# --set dataset.path=<a synth_f folder>.
base: [../presets/cpu/model.yaml, mono.yaml]
dataset: {max_train_samples: 8, max_val_samples: 4}
train: {epochs: 2, batch_size: 4, log_every: 1, threads: 2}
