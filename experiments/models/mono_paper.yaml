# F3Loc_s, paper setting.
base: base_paper.yaml
model: {type: mono}
