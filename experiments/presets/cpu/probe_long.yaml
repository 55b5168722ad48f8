# CPU preset, the longer probe (experiments/models/probe_long.yaml): the fine-tuning schedule of
# model.yaml (at most 16 epochs, at least 10, the learning rate divided by 10 every 4 epochs, early
# stop on the validation loss), so that a probe row stops where its validation loss does, as the
# fine-tuned rows do. A depth-4 probe epoch costs about half a depth-4 fine-tuning epoch (the
# frozen trunk needs no gradient).
optim: {lr_step_epochs: 4}
train: {epochs: 16, min_epochs: 10}
