# Table 5 ablation: neither data cleaning nor distance refinement.
base: room_style.yaml
cleaning: {enabled: false}
room_style: {refinement: {lambda: 0}}
