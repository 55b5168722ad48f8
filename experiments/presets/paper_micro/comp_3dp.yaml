# The paper preset's comp_3dp.yaml, unchanged (paper_micro).
base: ../paper/comp_3dp.yaml
