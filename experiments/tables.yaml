# The paper's Tables 1, 2, 3, 5 and 6: rows, the numbers the paper reports (Gibson / Structured3D,
# in %, RMSE in m) and where `floc tables` finds the measured ones, relative to the run folder
# (runs/<preset>); "{set}" is each column group's key, "{seed}" the training seed ("" for seed 0,
# "@k" for seed k: the runs reproduce.sh --seeds makes). A row without `result` says why in
# `note`. `id` names a row for `comparisons`: pairs [A, B] whose recall difference the table
# tests on their shared test items (floc tables: bootstrap interval and McNemar's p). `kind` picks
# the columns (floc/eval/tables.h, TableMetrics): recall (single-frame), tracking (the paper's
# Table 2) or tracking_detail (also success after 5, 10 and 20 updates and the updates to 0.5 m).
# scripts/reproduce.sh produces exactly the result files these rows name (floc tables --results),
# each by the stage that floc plan --results reads from its name (floc/plan/result_stage.h, which
# refuses a name outside this grammar or a run that runs.yaml does not have): eval/<model>_<set> (the model of experiments/runs.yaml evaluated on the set),
# eval/<variant>_<model>_<set> (variant mcl: MCL on the model's rays; posefree: source poses at
# the reference; constant: the no-image baseline at the model's column count),
# eval/oracle_<histogram|mcl>_<set>, eval/oracle_cols_<model>_<set> (ground-truth depths at the
# model's column count), eval/track_<model>, eval/track_oracle, eval/pfnet_<set> and eval/laser_<set> (the PF-net and LASER
# re-implementations, trained on synth_f for f and g, on synth_s3d for s3d; seed k: pfnet@k_<set>,
# laser@k_<set>) and eval/track_laser[@k]; the prefix roomprior_ (eval/roomprior_<result>,
# eval/track_roomprior_<model|oracle>) is the same result with the room prior at the true room
# type (reproduce.sh's ROOM_PRIOR flags), and roomprior0_ the same models' result without it
# (their own evaluation, paired with the prior's); the prefix roomcls_ (eval/roomcls_<model>_<set>,
# eval/track_roomcls_<model>) is the room prior fed by a linear room-type classifier on the model's
# trunk and roomdisc_ by the room discriminator (the clusters of the room style encoder of the
# model's seed), each trained on the map's room labels of synth_f's training frames
# (reproduce.sh's ROOM_CLS and ROOM_DISC flags); the prefix track_hard_ (eval/track_hard_<model|
# oracle|laser>, track_hard_exact_oracle, track_hard_roomprior_oracle) is tracking on the hard
# set (reproduce.sh's HARD_TRACK_CONFIG) with noisy odometry. Paper numbers are copied from the
# paper's tables.
table1:
  title: "Table 1: single-frame, multi-frame and adaptive localization"
  kind: recall
  sets: {f: "synth_f (paper: Gibson(f))", g: "synth_g (paper: Gibson(g))"}
  rows:
    - {method: "PF-net (re-impl.; 56 x 56 RGB, wall map 0.16 m cells, K = 1000, global init, 4 views)", paper: {f: [0, 2.0, 6.9, 1.2], g: [1.0, 1.9, 5.6, 1.9]}, result: "eval/pfnet{seed}_{set}.json"}
    - {method: "MCL (F3Loc_s's learned rays, 4 views)", paper: {f: [1.6, 4.9, 12.1, 8.2], g: [2.3, 6.2, 9.7, 7.3]}, result: "eval/mcl_f3loc_s{seed}_{set}.json"}
    - {method: "MCL (oracle: ground-truth depths, 4 views)", paper: {}, result: "eval/oracle_mcl_{set}.json"}
    - {method: "LASER (re-impl.; ResNet-18, D = 64, no semantics, single view)", paper: {f: [0.4, 6.7, 13.0, 10.4], g: [0.7, 7.0, 11.8, 9.5]}, result: "eval/laser{seed}_{set}.json"}
    - {id: f3loc_s, method: F3Loc_s, paper: {f: [4.7, 28.6, 36.6, 35.1], g: [4.3, 26.7, 33.7, 32.3]}, result: "eval/f3loc_s{seed}_{set}.json"}
    - {id: f3loc_m, method: F3Loc_m, paper: {f: [13.2, 40.9, 45.2, 43.7], g: [9.3, 27.0, 31.0, 29.2]}, result: "eval/f3loc_m{seed}_{set}.json"}
    - {method: "F3Loc_m, source poses at the reference (diagnostic)", paper: {}, result: "eval/posefree_f3loc_m{seed}_{set}.json"}
    - {id: f3loc_f, method: F3Loc_f, paper: {f: [14.3, 42.1, 47.4, 45.6], g: [12.2, 39.4, 44.5, 43.2]}, result: "eval/f3loc_f{seed}_{set}.json"}
    - {id: pri3d_s, method: "3DP-as-described_s (Pri3D-style pre-training; not the authors' code)", paper: {f: [5.3, 33.2, 39.8, 38.4], g: [9.4, 37.4, 43.1, 41.5]}, result: "eval/pri3d_s{seed}_{set}.json"}
    - {id: pri3d_m, method: "3DP-as-described_m (Pri3D-style; 3DP's full trunk + upsampling; conv1-layer2 from 3DP-as-described_s, layer3-4 from the encoder)", paper: {f: [15.3, 42.5, 47.4, 45.9], g: [11.2, 36.3, 41.6, 39.8]}, result: "eval/pri3d_m{seed}_{set}.json"}
    - {method: "3DP-as-described_m, source poses at the reference (diagnostic)", paper: {}, result: "eval/posefree_pri3d_m{seed}_{set}.json"}
    - {id: pri3d_f, method: "3DP-as-described_f (Pri3D-style)", paper: {f: [16.0, 45.2, 50.0, 48.7], g: [13.7, 41.5, 46.4, 44.5]}, result: "eval/pri3d_f{seed}_{set}.json"}
    - {id: simclr_s, method: "SimCLR_s (crop, flip, brightness and contrast jitter; no hue, grayscale or blur)", paper: {}, result: "eval/simclr_s{seed}_{set}.json"}
    - {method: DepthAlign_s (3DP-style), paper: {}, result: "eval/depth_align_s{seed}_{set}.json"}
    - {id: ours_s, method: Ours_s, paper: {f: [8.3, 38.5, 45.3, 43.6], g: [10.7, 38.4, 44.3, 42.4]}, result: "eval/ours_s{seed}_{set}.json"}
    - {id: room_type_s, method: "Room-type supervised_s (positive control; uses room labels)", paper: {}, result: "eval/room_type_s{seed}_{set}.json"}
    - {id: ours_m, method: Ours_m, paper: {f: [15.6, 44.3, 49.5, 47.7], g: [12.8, 37.7, 44.6, 41.9]}, result: "eval/ours_m{seed}_{set}.json"}
    - {method: "Ours_m, source poses at the reference (diagnostic)", paper: {}, result: "eval/posefree_ours_m{seed}_{set}.json"}
    - {id: ours_f, method: Ours_f, paper: {f: [16.5, 47.3, 51.7, 50.0], g: [14.3, 42.6, 48.5, 45.9]}, result: "eval/ours_f{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at F3Loc_s's column count)", paper: {}, result: "eval/constant_f3loc_s_{set}.json"}
    - {id: oracle_s, method: "Oracle at F3Loc_s's column count (ground-truth depths)", paper: {}, result: "eval/oracle_cols_f3loc_s_{set}.json"}
    - {method: "Oracle at F3Loc_m's column count (ground-truth depths)", paper: {}, result: "eval/oracle_cols_f3loc_m_{set}.json"}
    - {id: oracle_s_prior, method: "Oracle at F3Loc_s's column count + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/roomprior_oracle_cols_f3loc_s_{set}.json"}
    - {id: f3loc_s_noprior, method: "F3Loc_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/roomprior0_f3loc_s{seed}_{set}.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/roomprior_f3loc_s{seed}_{set}.json"}
    - {id: f3loc_s_cls, method: "F3Loc_s + room prior (classifier on its trunk, trained on the map's room labels; needs room-labelled floorplans)", paper: {}, result: "eval/roomcls_f3loc_s{seed}_{set}.json"}
    - {id: ours_s_noprior, method: "Ours_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/roomprior0_ours_s{seed}_{set}.json"}
    - {id: ours_s_disc, method: "Ours_s + room prior (room discriminator: room style clusters, types from the map's labels; needs room-labelled floorplans)", paper: {}, result: "eval/roomdisc_ours_s{seed}_{set}.json"}
  comparisons: [[ours_s, f3loc_s], [ours_m, f3loc_m], [ours_f, f3loc_f], [f3loc_m, f3loc_s], [f3loc_f, f3loc_s], [f3loc_f, f3loc_m], [ours_s, pri3d_s], [ours_m, pri3d_m], [ours_f, pri3d_f], [f3loc_s, constant], [ours_s, constant], [oracle_s_prior, oracle_s], [f3loc_s_prior, f3loc_s_noprior], [f3loc_s_cls, f3loc_s_noprior], [ours_s_disc, ours_s_noprior], [f3loc_s_prior, f3loc_s_cls], [room_type_s, f3loc_s], [ours_s, room_type_s]]
table2:
  title: "Table 2: long-sequence tracking with the histogram filter"
  kind: tracking
  sets: {t: "synth_t (paper: Gibson(t))"}
  rows:
    - {id: f3loc_s, method: F3Loc_s, paper: {t: [35.1, 89.2, 0.18, 0.88]}, result: "eval/track_f3loc_s{seed}.json"}
    - {id: pri3d_s, method: "3DP-as-described_s (Pri3D-style pre-training; not the authors' code)", paper: {t: [54.1, 89.2, 0.16, 0.75]}, result: "eval/track_pri3d_s{seed}.json"}
    - {method: DepthAlign_s (3DP-style), paper: {}, result: "eval/track_depth_align_s{seed}.json"}
    - {id: ours_s, method: Ours_s, paper: {t: [67.6, 94.6, 0.13, 0.51]}, result: "eval/track_ours_s{seed}.json"}
    - {id: oracle, method: Oracle (ground-truth depths), paper: {}, result: "eval/track_oracle.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/track_roomprior_oracle.json"}
    - {id: f3loc_s_noprior, method: "F3Loc_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/track_roomprior0_f3loc_s{seed}.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/track_roomprior_f3loc_s{seed}.json"}
    - {id: f3loc_s_cls, method: "F3Loc_s + room prior (classifier on its trunk, trained on the map's room labels; needs room-labelled floorplans)", paper: {}, result: "eval/track_roomcls_f3loc_s{seed}.json"}
    - {id: ours_s_noprior, method: "Ours_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/track_roomprior0_ours_s{seed}.json"}
    - {id: ours_s_disc, method: "Ours_s + room prior (room discriminator: room style clusters, types from the map's labels; needs room-labelled floorplans)", paper: {}, result: "eval/track_roomdisc_ours_s{seed}.json"}
    - {method: "LASER scores + F3Loc histogram filter (re-impl.; ResNet-18, D = 64, no semantics)", paper: {t: [null, 59.5, 0.39, 1.96]}, result: "eval/track_laser{seed}.json"}
  comparisons: [[ours_s, f3loc_s], [ours_s, pri3d_s], [oracle_prior, oracle], [f3loc_s_prior, f3loc_s_noprior], [f3loc_s_cls, f3loc_s_noprior], [ours_s_disc, ours_s_noprior]]
table2h:
  title: "Table 2 on a harder set: 12-15-room floors with repeated geometry, noisy odometry (not in the paper)"
  kind: tracking_detail
  sets: {t: "synth_t hard (experiments/data/track_hard.yaml; odometry: experiments/oracle/track_noisy.yaml)"}
  rows:
    - {id: f3loc_s, method: "F3Loc_s (noisy odometry)", paper: {}, result: "eval/track_hard_f3loc_s{seed}.json"}
    - {id: pri3d_s, method: "3DP-as-described_s (Pri3D-style pre-training; not the authors' code; noisy odometry)", paper: {}, result: "eval/track_hard_pri3d_s{seed}.json"}
    - {id: ours_s, method: "Ours_s (noisy odometry)", paper: {}, result: "eval/track_hard_ours_s{seed}.json"}
    - {id: laser, method: "LASER scores + F3Loc histogram filter (re-impl.; noisy odometry)", paper: {}, result: "eval/track_hard_laser{seed}.json"}
    - {id: oracle, method: "Oracle (ground-truth depths; noisy odometry)", paper: {}, result: "eval/track_hard_oracle.json"}
    - {id: oracle_exact, method: "Oracle (ground-truth depths; exact odometry, the diagnostic)", paper: {}, result: "eval/track_hard_exact_oracle.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type; noisy odometry)", paper: {}, result: "eval/track_hard_roomprior_oracle.json"}
  comparisons: [[ours_s, f3loc_s], [ours_s, pri3d_s], [laser, f3loc_s], [oracle, oracle_exact], [oracle_prior, oracle]]
table3:
  title: "Table 3: single-frame localization, Structured3D-like split (80 deg FOV)"
  kind: recall
  sets: {s3d: "synth_s3d (paper: Structured3D (full))"}
  rows:
    - {method: "PF-net (re-impl.; 56 x 56 RGB, wall map 0.16 m cells, K = 1000, global init, single view)", paper: {s3d: [0.2, 1.3, 3.2, 0.9]}, result: "eval/pfnet{seed}_{set}.json"}
    - {method: "MCL (F3Loc_s's learned rays, 1 frame)", paper: {s3d: [1.3, 5.2, 7.8, 6.4]}, result: "eval/mcl_s3d_f3loc_s{seed}_{set}.json"}
    - {method: "MCL (oracle: ground-truth depths)", paper: {}, result: "eval/oracle_mcl_{set}.json"}
    - {method: "LASER (re-impl.; ResNet-18, D = 64, no semantics, single view)", paper: {s3d: [0.7, 6.4, 10.4, 8.7]}, result: "eval/laser{seed}_{set}.json"}
    - {id: f3loc_s, method: F3Loc_s, paper: {s3d: [1.5, 14.6, 22.4, 21.3]}, result: "eval/s3d_f3loc_s{seed}_{set}.json"}
    - {id: pri3d_s, method: "3DP-as-described_s (Pri3D-style pre-training; not the authors' code)", paper: {s3d: [5.6, 27.4, 55.5, 24.0]}, result: "eval/s3d_pri3d_s{seed}_{set}.json"}
    - {id: ours_s, method: Ours_s, paper: {s3d: [6.4, 28.6, 56.9, 25.2]}, result: "eval/s3d_ours_s{seed}_{set}.json"}
    - {id: oracle, method: Oracle, paper: {s3d: [61.0, 93.8, 94.9, 94.6]}, result: "eval/oracle_histogram_{set}.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/roomprior_oracle_histogram_{set}.json"}
    - {id: f3loc_s_noprior, method: "F3Loc_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/roomprior0_s3d_f3loc_s{seed}_{set}.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type; needs room-labelled floorplans)", paper: {}, result: "eval/roomprior_s3d_f3loc_s{seed}_{set}.json"}
    - {id: f3loc_s_cls, method: "F3Loc_s + room prior (classifier on its trunk, trained on the map's room labels; needs room-labelled floorplans)", paper: {}, result: "eval/roomcls_s3d_f3loc_s{seed}_{set}.json"}
    - {id: ours_s_noprior, method: "Ours_s, the weights of the room-prior row (without the prior)", paper: {}, result: "eval/roomprior0_s3d_ours_s{seed}_{set}.json"}
    - {id: ours_s_disc, method: "Ours_s + room prior (room discriminator: room style clusters, types from the map's labels; needs room-labelled floorplans)", paper: {}, result: "eval/roomdisc_s3d_ours_s{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at F3Loc_s's column count)", paper: {}, result: "eval/constant_s3d_f3loc_s_{set}.json"}
  comparisons: [[ours_s, f3loc_s], [f3loc_s, constant], [ours_s, constant], [oracle_prior, oracle], [f3loc_s_prior, f3loc_s_noprior], [f3loc_s_cls, f3loc_s_noprior], [ours_s_disc, ours_s_noprior]]
table5:
  title: "Table 5: data cleaning x distance refinement (Ours_s)"
  kind: recall
  sets: {g: "synth_g (paper: Gibson(g))"}
  rows:
    - {id: neither, method: "cleaning - / refinement -", paper: {}, result: "eval/ours_s_neither{seed}_{set}.json"}
    - {id: clean_only, method: "cleaning + / refinement -", paper: {g: [9.4, 34.7, 42.1, 39.5]}, result: "eval/ours_s_clean_only{seed}_{set}.json"}
    - {id: refine_only, method: "cleaning - / refinement +", paper: {g: [9.8, 36.8, 43.0, 41.2]}, result: "eval/ours_s_refine_only{seed}_{set}.json"}
    - {id: full, method: "cleaning + / refinement +", paper: {g: [10.7, 38.4, 44.3, 42.4]}, result: "eval/ours_s{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at F3Loc_s's column count)", paper: {}, result: "eval/constant_f3loc_s_{set}.json"}
  comparisons: [[full, neither], [full, clean_only], [full, refine_only]]
table6:
  title: "Table 6: FLoc fine-tuning from other unsupervised pre-trainings (single-frame)"
  kind: recall
  sets: {g: "synth_g (paper: Gibson(g))"}
  rows:
    - {id: none, method: "none (F3Loc_s)", paper: {g: [4.3, 26.7, 33.7, 32.3]}, result: "eval/f3loc_s{seed}_{set}.json"}
    - {id: simclr, method: "SimCLR (crop, flip, brightness and contrast jitter; no hue, grayscale or blur)", paper: {g: [4.7, 28.2, 35.3, 34.6]}, result: "eval/simclr_s{seed}_{set}.json"}
    - {id: crl, method: "CRL-style (ours: SimCLR on views drawn by their loss; no RL; NT-Xent tau 0.2, CRL 0.07)", paper: {g: [5.0, 29.7, 37.2, 35.8]}, result: "eval/crl_s{seed}_{set}.json"}
    - {id: ego2map, method: "Ego2-Map-style (ours: image / top-down class map InfoNCE; no RL, no language)", paper: {g: [5.7, 30.6, 36.9, 35.2]}, result: "eval/ego2map_s{seed}_{set}.json"}
    - {id: ecl, method: "ECL-style (ours: 4-heading windows vs a PointNet of their semantic cloud + inverse dynamics; no RL, GT classes)", paper: {g: [7.1, 34.8, 40.5, 38.7]}, result: "eval/ecl_s{seed}_{set}.json"}
    - {id: spa, method: "SPA-style (ours: ResNet-18; voxel unprojection; density volume rendering of RGB + depth; no semantic teacher)", paper: {g: [8.3, 35.7, 41.4, 39.5]}, result: "eval/spa_s{seed}_{set}.json"}
    - {id: pri3d, method: "3DP-as-described (Pri3D-style: cross-view pixel + 2D-3D point contrast; not the authors' code)", paper: {g: [9.4, 37.4, 43.1, 41.5]}, result: "eval/pri3d_s{seed}_{set}.json"}
    - {id: depth_align, method: "Image-depth alignment (3DP-style, ours)", paper: {}, result: "eval/depth_align_s{seed}_{set}.json"}
    - {id: ours_s, method: Ours (room style), paper: {g: [10.7, 38.4, 44.3, 42.4]}, result: "eval/ours_s{seed}_{set}.json"}
    - {id: room_type, method: "Room-type supervised (positive control; uses room labels)", paper: {}, result: "eval/room_type_s{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at F3Loc_s's column count)", paper: {}, result: "eval/constant_f3loc_s_{set}.json"}
  comparisons: [[ours_s, none], [ours_s, simclr], [ours_s, crl], [ours_s, ego2map], [ours_s, ecl], [ours_s, spa], [ours_s, pri3d], [ours_s, depth_align], [none, constant], [room_type, none]]
table1_deep:
  title: "Trunk depth 4: the single-frame rows with a trunk that keeps layer3 and layer4 (CPU preset: ResNet-18, layer4 dilated, 10 columns), fine-tuned and probed"
  kind: recall
  sets: {f: "synth_f (paper: Gibson(f))", g: "synth_g (paper: Gibson(g))"}
  rows:
    - {id: none, method: "F3Loc_s (trunk to layer4)", paper: {}, result: "eval/f3loc_s_deep{seed}_{set}.json"}
    - {id: room_type, method: "Room-type supervised_s (positive control; uses room labels; trunk to layer4)", paper: {}, result: "eval/room_type_s_deep{seed}_{set}.json"}
    - {id: ours, method: "Ours_s (trunk to layer4)", paper: {}, result: "eval/ours_s_deep{seed}_{set}.json"}
    - {id: pri3d, method: "3DP-as-described_s (Pri3D-style; trunk to layer4)", paper: {}, result: "eval/pri3d_s_deep{seed}_{set}.json"}
    - {id: probe_none, method: "probe: none (F3Loc's initialization, frozen; trunk to layer4)", paper: {}, result: "eval/probe_none_deep{seed}_{set}.json"}
    - {id: probe_room_type, method: "probe: room-type supervised (control; uses room labels; frozen, trunk to layer4)", paper: {}, result: "eval/probe_room_type_deep{seed}_{set}.json"}
    - {id: probe_room_style, method: "probe: room style (ours, frozen; trunk to layer4)", paper: {}, result: "eval/probe_room_style_deep{seed}_{set}.json"}
    - {id: probe_pri3d, method: "probe: 3DP-as-described (frozen; trunk to layer4)", paper: {}, result: "eval/probe_pri3d_deep{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at 10 columns)", paper: {}, result: "eval/constant_f3loc_s_deep_{set}.json"}
    - {id: oracle, method: "Oracle at 10 columns (ground-truth depths)", paper: {}, result: "eval/oracle_cols_f3loc_s_deep_{set}.json"}
  comparisons: [[room_type, none], [ours, none], [ours, room_type], [pri3d, none], [ours, pri3d], [probe_room_type, probe_none], [probe_room_style, probe_none], [probe_room_style, probe_room_type], [none, constant]]
label_fractions:
  title: "Label efficiency at trunk depth 4: fine-tuning on 1/8, 1/4, 1/2 and all of the training floors (as many steps each), single-frame"
  kind: recall
  sets: {f: "synth_f", g: "synth_g"}
  rows:
    - {id: none_8, method: "F3Loc_s (trunk to layer4), 1/8 of the training floors", paper: {}, result: "eval/f3loc_s_deep_1of8{seed}_{set}.json"}
    - {id: ctl_8, method: "Room-type supervised_s (positive control; uses room labels; trunk to layer4), 1/8 of the training floors", paper: {}, result: "eval/room_type_s_deep_1of8{seed}_{set}.json"}
    - {id: ours_8, method: "Ours_s (trunk to layer4), 1/8 of the training floors", paper: {}, result: "eval/ours_s_deep_1of8{seed}_{set}.json"}
    - {id: pri3d_8, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/8 of the training floors", paper: {}, result: "eval/pri3d_s_deep_1of8{seed}_{set}.json"}
    - {id: none_4, method: "F3Loc_s (trunk to layer4), 1/4 of the training floors", paper: {}, result: "eval/f3loc_s_deep_1of4{seed}_{set}.json"}
    - {id: ctl_4, method: "Room-type supervised_s (positive control; uses room labels; trunk to layer4), 1/4 of the training floors", paper: {}, result: "eval/room_type_s_deep_1of4{seed}_{set}.json"}
    - {id: ours_4, method: "Ours_s (trunk to layer4), 1/4 of the training floors", paper: {}, result: "eval/ours_s_deep_1of4{seed}_{set}.json"}
    - {id: pri3d_4, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/4 of the training floors", paper: {}, result: "eval/pri3d_s_deep_1of4{seed}_{set}.json"}
    - {id: none_2, method: "F3Loc_s (trunk to layer4), 1/2 of the training floors", paper: {}, result: "eval/f3loc_s_deep_1of2{seed}_{set}.json"}
    - {id: ctl_2, method: "Room-type supervised_s (positive control; uses room labels; trunk to layer4), 1/2 of the training floors", paper: {}, result: "eval/room_type_s_deep_1of2{seed}_{set}.json"}
    - {id: ours_2, method: "Ours_s (trunk to layer4), 1/2 of the training floors", paper: {}, result: "eval/ours_s_deep_1of2{seed}_{set}.json"}
    - {id: pri3d_2, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), 1/2 of the training floors", paper: {}, result: "eval/pri3d_s_deep_1of2{seed}_{set}.json"}
    - {id: none_1, method: "F3Loc_s (trunk to layer4), all of the training floors", paper: {}, result: "eval/f3loc_s_deep{seed}_{set}.json"}
    - {id: ctl_1, method: "Room-type supervised_s (positive control; uses room labels; trunk to layer4), all of the training floors", paper: {}, result: "eval/room_type_s_deep{seed}_{set}.json"}
    - {id: ours_1, method: "Ours_s (trunk to layer4), all of the training floors", paper: {}, result: "eval/ours_s_deep{seed}_{set}.json"}
    - {id: pri3d_1, method: "3DP-as-described_s (Pri3D-style; trunk to layer4), all of the training floors", paper: {}, result: "eval/pri3d_s_deep{seed}_{set}.json"}
  comparisons: [[ctl_8, none_8], [ours_8, none_8], [ours_8, ctl_8], [ctl_4, none_4], [ours_4, none_4], [ours_4, ctl_4], [ctl_2, none_2], [ours_2, none_2], [ours_2, ctl_2], [ctl_1, none_1], [ours_1, none_1], [ours_1, ctl_1]]
table6_probe:
  title: "Table 6, probe: each pre-trained encoder frozen, only the head trained (single-frame)"
  kind: recall
  sets: {g: "synth_g (the paper has no probe)"}
  rows:
    - {id: none, method: "none (F3Loc's initialization, frozen)", paper: {}, result: "eval/probe_none{seed}_{set}.json"}
    - {id: room_style, method: "room style (ours, frozen)", paper: {}, result: "eval/probe_room_style{seed}_{set}.json"}
    - {id: simclr, method: "SimCLR, no hue, grayscale or blur (frozen)", paper: {}, result: "eval/probe_simclr{seed}_{set}.json"}
    - {id: crl, method: "CRL-style, no RL, tau 0.2 (frozen)", paper: {}, result: "eval/probe_crl{seed}_{set}.json"}
    - {id: ego2map, method: "Ego2-Map-style (frozen)", paper: {}, result: "eval/probe_ego2map{seed}_{set}.json"}
    - {id: depth_align, method: "Image-depth alignment, 3DP-style (frozen)", paper: {}, result: "eval/probe_depth_align{seed}_{set}.json"}
    - {id: ecl, method: "ECL-style, no RL (frozen)", paper: {}, result: "eval/probe_ecl{seed}_{set}.json"}
    - {id: pri3d, method: "3DP-as-described, Pri3D-style (frozen)", paper: {}, result: "eval/probe_pri3d{seed}_{set}.json"}
    - {id: spa, method: "SPA-style, no teacher (frozen)", paper: {}, result: "eval/probe_spa{seed}_{set}.json"}
    - {id: room_type, method: "Room-type supervised, positive control; uses room labels (frozen)", paper: {}, result: "eval/probe_room_type{seed}_{set}.json"}
    - {id: constant, method: "Constant depth (no image; training mean at F3Loc_s's column count)", paper: {}, result: "eval/constant_f3loc_s_{set}.json"}
  comparisons: [[room_style, none], [room_style, simclr], [room_style, crl], [room_style, ego2map], [room_style, ecl], [room_style, spa], [room_style, pri3d], [room_style, depth_align], [none, constant], [room_type, none]]
