# The single-frame variant on the Structured3D layout (Table 3): single perspective frames,
# maps at 0.02 m/px, 9 rays and a 20 m DESDF as the reference's S3D setting (the image size is
# the preset's: presets/<preset>/mono_s3d.yaml).
model: {type: mono}
dataset: {resolution_m_per_px: 0.02}
localization: {rays: {num_rays: 9}, desdf: {max_range_m: 20.0}}
