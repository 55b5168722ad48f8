# The paper preset's mv_3dp.yaml, unchanged (paper_micro).
base: ../paper/mv_3dp.yaml
