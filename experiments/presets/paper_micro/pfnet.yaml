# The paper preset's pfnet.yaml, unchanged (paper_micro).
base: ../paper/pfnet.yaml
