# The hard-threshold selector (mono when the positions vary less than 0.005 m^2): evaluation
# only, over the branches of a fusion run.
model: {type: hard}
