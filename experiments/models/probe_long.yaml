# The encoder probe on a longer budget, an overlay of the probe variant (runs.yaml: variant:
# [probe, deep, probe_long]): the frozen-trunk probe trains its head on the preset's schedule in
# presets/<preset>/probe_long.yaml instead of probe.yaml's. Used by the depth-4 probe rows, whose
# validation loss was still falling at the end of the CPU preset's 4 probe epochs; the network and
# the frozen trunk are probe.yaml's.
{}
