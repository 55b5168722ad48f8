# The paper preset's laser.yaml, unchanged (paper_micro).
base: ../paper/laser.yaml
