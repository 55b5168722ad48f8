# F3Loc_m, paper setting.
base: base_paper.yaml
model: {type: mv}
