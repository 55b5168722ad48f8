# The encoder probe (Table 6, probe): the single-frame model with its trunk frozen at its
# initialization (a pre-trained encoder, or F3Loc's own for the "none" row); only the attention
# and the depth head train, for the preset's budget (presets/<preset>/probe.yaml). It scores an
# encoder apart from the fine-tuning that the full rows add on top of it.
model: {type: mono}
train: {freeze_trunk: true}
