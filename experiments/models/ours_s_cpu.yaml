# Ours_s on the CPU preset: F3Loc_s with its trunk initialized from the room style encoder
# (experiments/pretrain/room_style_cpu.yaml), same budget and seed as mono_cpu.yaml.
base: mono_cpu.yaml
method: Ours_s
model: {trunk_init: runs/bench/pretrain/room_style/encoder.pt}
