# Oracle evaluation on a Structured3D-layout set (real S3D or synth_s3d): 0.02 m map pixels,
# 80 deg FOV, so 9 rays 10 deg apart (the reference uses 9 rays for S3D, 11 for Gibson).
base: default.yaml
resolution_m_per_px: 0.02
rays: {num_rays: 9}
desdf: {max_range_m: 20.0}  # the reference S3D DESDF range
