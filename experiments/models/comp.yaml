# The fusion variant (F3Loc_f, Ours_f): the learned selector over a mono and a mv branch, whose
# checkpoints floc plan sets (model.mono_checkpoint, model.mv_checkpoint).
model: {type: comp}
