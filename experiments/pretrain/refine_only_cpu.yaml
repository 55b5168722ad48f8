# Table 5 ablation: data cleaning off, distance refinement on (learnable lambda).
base: room_style_cpu.yaml
cleaning: {enabled: false}
