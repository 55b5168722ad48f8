# Label efficiency: fine-tuning on the first 1/4 of the training floors (runs.yaml: variant
# [mono, deep, floors_1of4]; split.yaml's order, so these floors are part of every larger
# fraction's), each sample 4 times an epoch: as many steps at each learning rate as on every
# floor, with the same epochs, schedule and stopping rule.
dataset: {train_floor_fraction: 0.25, train_repeat: 4}
