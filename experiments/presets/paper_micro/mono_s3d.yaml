# The paper preset's mono_s3d.yaml, unchanged (paper_micro).
base: ../paper/mono_s3d.yaml
