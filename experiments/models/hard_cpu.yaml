# The hard-threshold selector (mono when the positions vary less than 0.005 m^2): evaluation only.
base: comp_cpu.yaml
model: {type: hard}
