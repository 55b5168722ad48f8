# The paper preset's observation models with no ImageNet file: trunks from scratch. Used by the
# paper_micro preset (experiments/presets/paper_micro.sh: the paper's configs on a micro set, a
# few steps each); every other file here is the paper preset's own.
base: ../paper/model.yaml
model: {trunk_init: ""}
