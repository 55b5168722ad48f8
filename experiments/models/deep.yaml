# Trunk depth 4, an overlay of a single-frame variant (runs.yaml: variant: [mono, deep] or
# [probe, deep]): the fine-tuned trunk keeps layer3 and layer4, where an image-level
# pre-training objective puts its knowledge. The preset's deep.yaml sets the trunk; the paper
# preset's single-frame trunk keeps layer4 already (ResNet-50, layer4 dilated), so there the
# overlay changes nothing.
{}
