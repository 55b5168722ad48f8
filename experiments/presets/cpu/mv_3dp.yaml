# CPU preset, 3DP's multi-view net: ResNet-18 to layer4 (stride 32), then 2 x 2 transposed
# convolutions to 256 and 128 channels (stride 8: 20 columns and layer2's width, as the F3Loc_m
# rows), so the whole encoder of the pre-training is in the trunk. Batch and schedule as mv.yaml.
base: mv.yaml
model: {mv: {trunk: {last_layer: 4}, upsample: [256, 128]}}
