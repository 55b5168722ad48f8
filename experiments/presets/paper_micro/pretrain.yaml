# The paper preset's pre-training with no ImageNet file: the encoder from scratch (paper_micro).
base: ../paper/pretrain.yaml
encoder: {init: ""}
