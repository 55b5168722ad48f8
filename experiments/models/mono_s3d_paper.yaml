# F3Loc_s on Structured3D at the paper's settings (Table 3): mono_paper.yaml on the S3D layout
# (640 x 360 perspective frames, maps at 0.02 m/px, 9 rays, a 20 m DESDF).
base: mono_paper.yaml
dataset: {path: data/s3d, resolution_m_per_px: 0.02}
images: {width: 640, height: 360}
localization: {rays: {num_rays: 9}, desdf: {max_range_m: 20.0}}
