# The paper preset's probe.yaml, unchanged (paper_micro).
base: ../paper/probe.yaml
