# F3Loc_s on the CPU preset.
base: base_cpu.yaml
model: {type: mono}
