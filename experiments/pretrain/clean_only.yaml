# Table 5 ablation: data cleaning on, distance refinement off (lambda = 0).
base: room_style.yaml
room_style: {refinement: {lambda: 0}}
