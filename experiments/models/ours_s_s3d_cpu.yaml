# Ours_s on the Structured3D layout (Table 3): mono_s3d_cpu.yaml with its trunk initialized from
# the room style encoder (pre-trained on the Gibson-layout episodes), same budget and seed.
base: mono_s3d_cpu.yaml
method: Ours_s
model: {trunk_init: runs/bench/pretrain/room_style/encoder.pt}
