# The single-frame variant (F3Loc_s and every _s row): monocular depth network.
model: {type: mono}
