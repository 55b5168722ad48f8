# Table 5 ablation: data cleaning off, distance refinement on (learnable lambda).
base: room_style.yaml
cleaning: {enabled: false}
