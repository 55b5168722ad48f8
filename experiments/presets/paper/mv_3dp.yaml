# Paper preset, 3DP's multi-view net as released: ResNet-50 to layer4 with layer4 dilated
# (stride 16), then 2 x 2 transposed convolutions to 512 and 256 channels (stride 4: 160 columns).
model: {mv: {trunk: {dilate: [false, false, true], last_layer: 4}, upsample: [512, 256]}}
