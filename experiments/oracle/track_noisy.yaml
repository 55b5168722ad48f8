# Tracking with odometry as a robot has it (Table 2's hard rows): the default oracle settings,
# with Gaussian odometry noise on every step, sigma = 15 % of the step's size plus a floor
# (1.5 cm, 0.015 rad; the defaults of floc/eval/oracle.h, a stated choice), the same draws for
# every row (seeded by the scene and the piece). The models' tracking takes the same keys under
# `localization.odometry`.
base: default.yaml
odometry:
  noise: gaussian
  trans_frac: 0.15
  trans_m: 0.015
  yaw_frac: 0.15
  yaw_rad: 0.015
  seed: 0
