# Every run of the reproduction, in one place: the pre-trainings and the observation models,
# what each is initialized from, the data it trains on, and its label in the tables
# (tables.yaml reads eval/<model>_<set>.json). `floc plan` composes each run's config from the
# preset (experiments/presets/<cpu|paper>/), the run's config here and this file's settings,
# and scripts/reproduce.sh runs them. Nothing here depends on the preset or the run folder.
#
# pretrain.<name>: config (experiments/pretrain/<config>.yaml); maps: the set whose map.png
#   files depth_align casts its targets on, or whose semantics.png ego2map crops (f, g).
# models.<name>: variant (experiments/models/<variant>.yaml, plus the preset's
#   presets/<preset>/<variant>.yaml where present; a list composes several in order); data: the
#   training set (f: *_f, s3d: *_s3d); init_from: the pre-training whose encoder initializes
#   the trunk; trunk_from: the model run whose trunk (best.pt) initializes it instead (the
#   multi-view rows start from the single-frame row of the same initialization: from scratch,
#   the multi-view net stayed at the no-image floor on the bench, val loss 0.73 after 4 epochs
#   against 0.34 from F3Loc_s's trunk), or, with init_from too, goes over the encoder as far as
#   it reaches (3DP_m's trunk to layer4: conv1-layer2 from 3DP_s, layer3-4 from the encoder); branches: the mono and mv runs a fusion model loads; method: the table label (default: F3Loc_<variant>).
# probe_*: the encoder probe (variant probe: the trunk frozen at the pre-trained encoder, only
#   the head trains), one per Table 6 pre-training and one for F3Loc's own initialization.
pretrain:
  room_style: {config: room_style}
  clean_only: {config: clean_only}
  refine_only: {config: refine_only}
  neither: {config: neither}
  simclr: {config: simclr}
  depth_align: {config: depth_align, maps: f}
  ego2map: {config: ego2map, maps: f}
  crl: {config: crl}
  pri3d: {config: pri3d}
  ecl: {config: ecl}
  spa: {config: spa}
  room_type: {config: room_type}
models:
  f3loc_s: {variant: mono, data: f}
  f3loc_m: {variant: mv, data: f, trunk_from: f3loc_s, method: "F3Loc_m (trunk from F3Loc_s)"}
  f3loc_f: {variant: comp, data: f, branches: {mono: f3loc_s, mv: f3loc_m}}
  ours_s: {variant: mono, data: f, init_from: room_style, method: Ours_s}
  ours_m: {variant: mv, data: f, trunk_from: ours_s, method: "Ours_m (trunk from Ours_s)"}
  ours_f: {variant: comp, data: f, branches: {mono: ours_s, mv: ours_m}, method: Ours_f}
  simclr_s: {variant: mono, data: f, init_from: simclr, method: SimCLR_s}
  depth_align_s: {variant: mono, data: f, init_from: depth_align, method: DepthAlign_s}
  ego2map_s: {variant: mono, data: f, init_from: ego2map, method: "Ego2-Map-style_s"}
  crl_s: {variant: mono, data: f, init_from: crl, method: "CRL-style_s (no RL)"}
  ecl_s: {variant: mono, data: f, init_from: ecl, method: "ECL-style_s (no RL)"}
  spa_s: {variant: mono, data: f, init_from: spa, method: "SPA-style_s (no teacher)"}
  room_type_s: {variant: mono, data: f, init_from: room_type, method: "Room-type supervised_s (control; uses room labels)"}
  pri3d_s: {variant: mono, data: f, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style; not the authors' code)"}
  pri3d_m: {variant: mv_3dp, data: f, init_from: pri3d, trunk_from: pri3d_s, method: "3DP-as-described_m (Pri3D-style; 3DP's full trunk + upsampling; conv1-layer2 from 3DP-as-described_s, layer3-4 from the encoder)"}
  pri3d_f: {variant: comp_3dp, data: f, branches: {mono: pri3d_s, mv: pri3d_m}, method: "3DP-as-described_f (Pri3D-style)"}
  ours_s_clean_only: {variant: mono, data: f, init_from: clean_only, method: "Ours_s (cleaning, no refinement)"}
  ours_s_refine_only: {variant: mono, data: f, init_from: refine_only, method: "Ours_s (refinement, no cleaning)"}
  ours_s_neither: {variant: mono, data: f, init_from: neither, method: "Ours_s (no cleaning, no refinement)"}
  probe_none: {variant: probe, data: f, method: "none (F3Loc's initialization)"}
  probe_room_style: {variant: probe, data: f, init_from: room_style, method: "room style (ours)"}
  probe_simclr: {variant: probe, data: f, init_from: simclr, method: SimCLR}
  probe_crl: {variant: probe, data: f, init_from: crl, method: "CRL-style (no RL)"}
  probe_ego2map: {variant: probe, data: f, init_from: ego2map, method: "Ego2-Map-style"}
  probe_depth_align: {variant: probe, data: f, init_from: depth_align, method: "Image-depth alignment (3DP-style)"}
  probe_ecl: {variant: probe, data: f, init_from: ecl, method: "ECL-style (no RL)"}
  probe_spa: {variant: probe, data: f, init_from: spa, method: "SPA-style (no teacher)"}
  probe_pri3d: {variant: probe, data: f, init_from: pri3d, method: "3DP-as-described (Pri3D-style)"}
  probe_room_type: {variant: probe, data: f, init_from: room_type, method: "Room-type supervised (control; uses room labels)"}
  # Trunk depth 4 (variant overlay deep: the trunk keeps layer3 and layer4; experiments/presets/
  # <preset>/deep.yaml): the single-frame rows whose comparison asks whether an encoder's
  # room knowledge survives fine-tuning, fine-tuned and probed (the probes on the fine-tuning's
  # schedule: overlay probe_long).
  f3loc_s_deep: {variant: [mono, deep], data: f, method: "F3Loc_s (trunk to layer4)"}
  ours_s_deep: {variant: [mono, deep], data: f, init_from: room_style, method: "Ours_s (trunk to layer4)"}
  room_type_s_deep: {variant: [mono, deep], data: f, init_from: room_type, method: "Room-type supervised_s (control; uses room labels; trunk to layer4)"}
  pri3d_s_deep: {variant: [mono, deep], data: f, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style; trunk to layer4)"}
  probe_none_deep: {variant: [probe, deep, probe_long], data: f, method: "none (F3Loc's initialization; trunk to layer4)"}
  probe_room_style_deep: {variant: [probe, deep, probe_long], data: f, init_from: room_style, method: "room style (ours; trunk to layer4)"}
  probe_room_type_deep: {variant: [probe, deep, probe_long], data: f, init_from: room_type, method: "Room-type supervised (control; uses room labels; trunk to layer4)"}
  probe_pri3d_deep: {variant: [probe, deep, probe_long], data: f, init_from: pri3d, method: "3DP-as-described (Pri3D-style; trunk to layer4)"}
  # Label efficiency at trunk depth 4 (overlays floors_1of8 / 1of4 / 1of2: the first part of the
  # training floors, as many steps as on all of them): scratch, Ours, the control and 3DP.
  f3loc_s_deep_1of8: {variant: [mono, deep, floors_1of8], data: f, method: "F3Loc_s (trunk to layer4), 1/8 of the training floors"}
  ours_s_deep_1of8: {variant: [mono, deep, floors_1of8], data: f, init_from: room_style, method: "Ours_s (trunk to layer4), 1/8 of the training floors"}
  room_type_s_deep_1of8: {variant: [mono, deep, floors_1of8], data: f, init_from: room_type, method: "Room-type supervised_s (control; uses room labels; trunk to layer4), 1/8 of the training floors"}
  pri3d_s_deep_1of8: {variant: [mono, deep, floors_1of8], data: f, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/8 of the training floors"}
  f3loc_s_deep_1of4: {variant: [mono, deep, floors_1of4], data: f, method: "F3Loc_s (trunk to layer4), 1/4 of the training floors"}
  ours_s_deep_1of4: {variant: [mono, deep, floors_1of4], data: f, init_from: room_style, method: "Ours_s (trunk to layer4), 1/4 of the training floors"}
  room_type_s_deep_1of4: {variant: [mono, deep, floors_1of4], data: f, init_from: room_type, method: "Room-type supervised_s (control; uses room labels; trunk to layer4), 1/4 of the training floors"}
  pri3d_s_deep_1of4: {variant: [mono, deep, floors_1of4], data: f, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/4 of the training floors"}
  f3loc_s_deep_1of2: {variant: [mono, deep, floors_1of2], data: f, method: "F3Loc_s (trunk to layer4), 1/2 of the training floors"}
  ours_s_deep_1of2: {variant: [mono, deep, floors_1of2], data: f, init_from: room_style, method: "Ours_s (trunk to layer4), 1/2 of the training floors"}
  room_type_s_deep_1of2: {variant: [mono, deep, floors_1of2], data: f, init_from: room_type, method: "Room-type supervised_s (control; uses room labels; trunk to layer4), 1/2 of the training floors"}
  pri3d_s_deep_1of2: {variant: [mono, deep, floors_1of2], data: f, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/2 of the training floors"}
  s3d_f3loc_s: {variant: mono_s3d, data: s3d}
  s3d_ours_s: {variant: mono_s3d, data: s3d, init_from: room_style, method: Ours_s}
  s3d_pri3d_s: {variant: mono_s3d, data: s3d, init_from: pri3d, method: "3DP-as-described_s (Pri3D-style)"}
