# LASER (Min et al., CVPR 2022, latent space rendering), re-implemented (floc/baselines/laser; no
# code copied: the public code is CC BY-NC-ND, read only for its settings):
# `floc laser-train --config experiments/baselines/laser.yaml --set dataset.path=<set>_f --out DIR`,
# `floc laser-eval --config ... --checkpoint DIR/best.pt --dataset <set>_f|<set>_g|<set>_s3d` and
# `floc laser-track --config ... --checkpoint DIR/best.pt --dataset <set>_t`.
# LASER's settings (train.py, eval.py) except where noted; the choices that are ours are named.
dataset:
  train_split: train
  val_split: val
  resolution_m_per_px: 0.01
images: {width: 160, height: 120}  # the observation models' input (the preset's)
model:
  descriptor_dim: 64     # D (LASER: 128)
  angle_codes: 8         # G incidence-angle codes (LASER: 32)
  distance_codes: 8      # H ray-length codes (LASER: 32)
  max_distance_m: 10.0   # the ray-length codes span [0, 10 m]
  ring_bins: 16          # V
  render_bins: 64        # Vr: the visibility bins, average-pooled to V
  trunk: {depth: 18, last_layer: 4}   # LASER: ResNet-50 to layer4
  point_width: 256       # PointNet 5-64-128-256, head 320-256-256 (LASER: 1088-1024-768-512)
  boundary: {spacing_m: 0.1, normal_radius_px: 3}   # points from map.png, ~0.1 m apart
  max_points: 2048       # LASER: 2,048 points per plan
train:
  epochs: 8
  floors_per_batch: 2    # a batch: 2 floors x 4 images (LASER: batch 8)
  images_per_floor: 4
  negatives: 48          # thirds: wrong rotation, wrong position, random (LASER: Q = 100)
  refine_poses: 20       # perturbed poses for the refinement head
  refine_radius_m: 0.5
  refine_yaw_deg: 30
  min_negative_distance_m: 0.5
  margin: 1.0
  refine_weight: 1.0
  lr: 0.001              # Adam at its default, as LASER
  rotate_floors: true    # global rotation augmentation
  patience: 2            # ours: early stopping on the validation loss, as every learned row
  min_delta: 0.01
  seed: 0
  threads: 0
filter:
  refine_iterations: 3   # after the grid argmax (Tables 1, 3)
  temperature: 0.05      # ours: Table 2's likelihood exp(score / temperature), not tuned
  grid_batch: 4096
localization: {}         # scenes and the DESDF grid (0.1 m, 36 orientations), as every localizer
