# F3Loc_s trained and evaluated on the Structured3D layout (Table 3; synth_s3d on this
# machine): single perspective frames at 160 x 90 (80 deg FOV), maps at 0.02 m/px, 9 rays and
# a 20 m DESDF as the reference's S3D setting. Same budget as mono_cpu.yaml.
base: mono_cpu.yaml
dataset: {path: runs/bench/data/synth_s3d, resolution_m_per_px: 0.02}
images: {width: 160, height: 90}
localization: {rays: {num_rays: 9}, desdf: {max_range_m: 20.0}}
