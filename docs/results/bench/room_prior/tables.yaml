rep_0:
  title: "Room prior at layout.repetition 0 (synth_f test floors of experiments/data/repetition.yaml)"
  kind: recall
  sets: {f: "synth_f at repetition 0"}
  rows:
    - {id: oracle, method: "Oracle (ground-truth depths; 20 columns)", result: "eval/oracle_none_0.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type)", result: "eval/oracle_truth_0.json"}
    - {id: f3loc_s, method: "F3Loc_s", result: "eval/f3loc_s_none{seed}_0.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type)", result: "eval/f3loc_s_truth{seed}_0.json"}
  comparisons: [[oracle_prior, oracle], [f3loc_s_prior, f3loc_s]]
rep_0.5:
  title: "Room prior at layout.repetition 0.5 (synth_f test floors of experiments/data/repetition.yaml)"
  kind: recall
  sets: {f: "synth_f at repetition 0.5"}
  rows:
    - {id: oracle, method: "Oracle (ground-truth depths; 20 columns)", result: "eval/oracle_none_0.5.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type)", result: "eval/oracle_truth_0.5.json"}
    - {id: f3loc_s, method: "F3Loc_s", result: "eval/f3loc_s_none{seed}_0.5.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type)", result: "eval/f3loc_s_truth{seed}_0.5.json"}
  comparisons: [[oracle_prior, oracle], [f3loc_s_prior, f3loc_s]]
rep_1:
  title: "Room prior at layout.repetition 1 (synth_f test floors of experiments/data/repetition.yaml)"
  kind: recall
  sets: {f: "synth_f at repetition 1"}
  rows:
    - {id: oracle, method: "Oracle (ground-truth depths; 20 columns)", result: "eval/oracle_none_1.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type)", result: "eval/oracle_truth_1.json"}
    - {id: f3loc_s, method: "F3Loc_s", result: "eval/f3loc_s_none{seed}_1.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type)", result: "eval/f3loc_s_truth{seed}_1.json"}
  comparisons: [[oracle_prior, oracle], [f3loc_s_prior, f3loc_s]]
