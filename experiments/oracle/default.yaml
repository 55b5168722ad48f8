# Oracle evaluation (ground-truth depths -> rays -> DESDF matching). Every key is optional;
# the values below are the defaults, which follow the F3Loc reference. Unknown keys are errors.
resolution_m_per_px: 0.01   # map.png resolution (Gibson 0.01; Structured3D 0.02)
layout: auto                # auto | chunks (gibson_f/g) | trajectory (gibson_t)
source_frames: 3            # L: a chunk holds L + 1 views; the last one is localized
depth_columns: 40           # depth40.txt (single-frame net) or depth160.txt (multi-view)
depth_source: file          # file: depthN.txt | map: cast on map.png
max_depth_m: 15.0           # cap for depths cast on the map
method: histogram           # histogram (F3Loc) | mcl (Monte Carlo localization)
mcl_frames: 4               # a multi-frame localizer (mcl) integrates this many views of each chunk
traj_len: 100               # tracking: frames per trajectory piece (the last 10 are scored)
max_scenes: 0               # 0: every scene of the split
threads: 0                  # 0: all cores (DESDF, likelihood, motion update: no nested key)
desdf:
  orientations: 36
  cell_size_m: 0.1
  max_range_m: 10.0         # evaluation clips the DESDF at 10 m, as the reference
rays:
  num_rays: 11              # V, 10 deg apart, centred on the optical axis
  ray_step_deg: 10.0        # (f_w is the set's camera.yaml F_W, Gibson 3/8: not a key)
likelihood:
  lambda: 40.0              # exp(-L1 / lambda)
motion:                     # the reference's gibson_t settings; the grid is the DESDF's
  sigma_yaw_rad: 0.1
  sigma_x_m: 0.1
  sigma_y_m: 0.1
  trans_kernel_size: 7
  rot_kernel_size: 7
mcl:
  num_particles: 10000
  motion_noise_xy_m: 0.05
  motion_noise_yaw_rad: 0.05
  resample_min_ess: 0.5
  estimate_radius_m: 0.5
  seed: 0
room_prior:                 # room-type evidence as a factor on the likelihood (filters/room_prior.h)
  source: none              # none | truth (one-hot at the true room's type: the upper bound)
  eps: 0.1                  # factor floor, (0, 1]; 1 is the identity
  beta: 1.0                 # exponent of (eps + (1 - eps) q)
odometry:                   # the ego-motion of tracking's motion update (floc/eval/oracle.h)
  noise: none               # none (exact relative poses) | gaussian
  trans_frac: 0.15          # gaussian: sigma per axis = trans_frac |step| + trans_m
  trans_m: 0.015
  yaw_frac: 0.15            # sigma of the rotation = yaw_frac |dyaw| + yaw_rad
  yaw_rad: 0.015
  seed: 0                   # with the scene and the piece, seeds each piece's noise
