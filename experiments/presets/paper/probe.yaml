# Paper preset, encoder probe: 20 epochs of the head on the frozen encoder (the same for every
# probe row).
train: {epochs: 20}
