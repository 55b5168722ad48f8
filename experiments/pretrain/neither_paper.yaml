# Table 5 ablation at the paper's settings: room_style_paper.yaml with the change of neither_cpu.yaml.
base: room_style_paper.yaml
cleaning: {enabled: false}
room_style: {refinement: {lambda: 0}}
