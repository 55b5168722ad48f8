# Paper preset, LASER baseline (experiments/baselines/laser.yaml): LASER's widths on Gibson's
# 640 x 480 frames (ResNet-50, D = 128, G = H = 32, Q = 100); the PointNet head stays ours.
images: {width: 640, height: 480}
model: {descriptor_dim: 128, angle_codes: 32, distance_codes: 32, trunk: {depth: 50, last_layer: 4},
        point_width: 1024}
train: {epochs: 100, negatives: 100, patience: 5}
