# F3Loc_m on the CPU preset.
base: base_cpu.yaml
model: {type: mv}
train: {batch_size: 4, epochs: 3}
