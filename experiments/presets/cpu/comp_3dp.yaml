# CPU preset, 3DP_f: comp.yaml's selector training over 3DP's multi-view branch (mv_3dp.yaml).
base: comp.yaml
model: {mv: {trunk: {last_layer: 4}, upsample: [256, 128]}}
