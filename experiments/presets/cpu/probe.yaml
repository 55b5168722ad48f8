# CPU preset, encoder probe: 4 epochs, the learning rate dropped after the third; a frozen trunk
# needs no gradient, so an epoch costs less than a fine-tuning epoch. The same for every probe row
# of one trunk depth (tests/configs_test.cpp); the depth-4 rows add probe_long.yaml, the
# fine-tuning's schedule.
optim: {lr_step_epochs: 3}
train: {epochs: 4, min_epochs: 4}
