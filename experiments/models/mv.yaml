# The multi-view variant (F3Loc_m, Ours_m): a cost volume over the L source views.
model: {type: mv}
