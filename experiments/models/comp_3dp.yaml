# The fusion variant over 3DP's multi-view network (3DP_f): comp.yaml with mv_3dp.yaml's
# multi-view branch (the preset's comp_3dp.yaml sets its trunk and upsampling).
base: comp.yaml
