# The paper preset's comp.yaml, unchanged (paper_micro).
base: ../paper/comp.yaml
