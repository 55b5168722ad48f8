# Ours_m on the CPU preset: F3Loc_m with its trunk (conv1 .. layer1) from the room style encoder.
base: mv_cpu.yaml
method: Ours_m
model: {trunk_init: runs/bench/pretrain/room_style/encoder.pt}
