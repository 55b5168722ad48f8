# Table 5 ablation at the paper's settings: room_style_paper.yaml with the change of clean_only_cpu.yaml.
base: room_style_paper.yaml
room_style: {refinement: {lambda: 0}}
