# Paper preset, 3DP_f: comp.yaml over 3DP's multi-view branch (mv_3dp.yaml).
base: comp.yaml
model: {mv: {trunk: {dilate: [false, false, true], last_layer: 4}, upsample: [512, 256]}}
