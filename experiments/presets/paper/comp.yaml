# Paper preset, fusion variant: both branches are loaded, so no ImageNet trunk; the selector
# trains 20 epochs (as Ours_f: compared rows get the same budget).
model: {trunk_init: ""}
train: {epochs: 20, batch_size: 8}
