# CPU preset, trunk depth 4 (experiments/models/deep.yaml): ResNet-18 to layer4, layer4's stride
# traded for dilation as in F3Loc's ResNet-50, so output stride 16: 10 columns at 160 x 120
# (Table 1's rows at this depth carry the oracle and the constant-depth baseline at 10 columns).
# A training step costs 3.2 times the layer2 trunk's (floc bench-models --config with one
# thread: 502 against 158 ms per batch of 8); keeping stride 8 (layer3 dilated too, 20 columns)
# would cost 7.2 times (1,141 ms).
model:
  mono:
    trunk: {depth: 18, dilate: [false, false, true], last_layer: 4}
