#!/usr/bin/env bash
# The room prior's two experiments beside the tables, from a bench run folder whose F3Loc_s seeds
# are trained (scripts/reproduce.sh --preset bench):
#  1. eps on the validation split: the oracle at F3Loc_s's column count with the true-type prior
#     on synth_f and synth_g val, eps in EPS_GRID; eps_selection.csv, and the chosen eps (the
#     largest of the grid at the best mean validation R@1 m), which reproduce.sh's ROOM_PRIOR_EPS
#     is set to.
#  2. R@1 m against layout.repetition (0, 0.5, 1): 12 new test floors generated at each
#     (experiments/data/repetition.yaml), the oracle and F3Loc_s (every trained seed; the models
#     trained once at 0.5) with and without the prior; repetition.csv (x, series, mean, low,
#     high: seeds' mean ± their std for F3Loc_s, the 95 % Wilson interval for the oracle),
#     repetition.png, and the paired comparisons of each repetition (tables/comparisons.csv).
# Usage: scripts/room_prior_sweep.sh RUN_DIR OUT_DIR [SEEDS]
#   RUN_DIR: e.g. runs/bench (data/, configs/, models/f3loc_s[@k]/best.pt); OUT_DIR: where the
#   results go (docs/results/bench/room_prior); SEEDS: F3Loc_s seeds to use (default 3)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
floc="${FLOC_BIN:-$here/build/floc/cli/floc}"
[ $# -ge 2 ] || { echo "usage: room_prior_sweep.sh RUN_DIR OUT_DIR [SEEDS]" >&2; exit 2; }
run="$1" out="$2" seeds="${3:-3}"
[ -d "$run/data/synth_f" ] || { echo "room_prior_sweep.sh: $run/data/synth_f does not exist" >&2; exit 2; }
EPS_GRID=(0.01 0.03 0.1 0.3)
tag() { if [ "$1" -eq 0 ]; then echo ""; else echo "@$1"; fi; }
for s in $(seq 0 $((seeds - 1))); do
  [ -f "$run/models/f3loc_s$(tag "$s")/best.pt" ] || { echo "room_prior_sweep.sh: $run/models/f3loc_s$(tag "$s")/best.pt missing" >&2; exit 2; }
done
# The generated test floors are data, not results: they go to the run folder.
mkdir -p "$out/eval" "$run/room_prior_data"
cols=$(sed -n 's/^ *"columns": *\([0-9]*\).*/\1/p' "$run/eval/f3loc_s_f.json" 2>/dev/null || true)
cols="${cols:-20}"
oracle() {  # oracle SET_DIR SPLIT OUT [flags]
  local dir="$1" split="$2" o="$3"
  shift 3
  [ -f "$o" ] || "$floc" eval-oracle --dataset "$dir" --split "$split" --depth-source map \
    --set "depth_columns=$cols" --out "$o" "$@" > /dev/null
}
value() { sed -n "s/^ *\"$2\": *\([-0-9.e]*\).*/\1/p" "$1" | head -n 1; }

# 1. eps on validation.
sel="$out/eps_selection.csv"
echo "set,eps,n,recall_1m" > "$sel.tmp"
for set in f g; do
  for eps in "${EPS_GRID[@]}"; do
    o="$out/eval/val_roomprior_${eps}_$set.json"
    oracle "$run/data/synth_$set" val "$o" --set room_prior.source=truth --set "room_prior.eps=$eps"
    echo "$set,$eps,$(value "$o" n),$(value "$o" recall_1m)" >> "$sel.tmp"
  done
done
mv "$sel.tmp" "$sel"
chosen=$(awk -F, 'NR > 1 { s[$2] += $4; n[$2]++ } END { for (e in s) { m = s[e] / n[e]; if (m > best + 1e-12 || (m > best - 1e-12 && e + 0 > be + 0)) { best = m; be = e } } print be }' "$sel")
echo "room_prior_sweep.sh: eps $chosen (validation, $sel)"

# 2. The repetition sweep.
spec="$out/tables.yaml"
: > "$spec.tmp"
for rep in 0 0.5 1; do
  data="$run/room_prior_data/rep_$rep"
  [ -f "$data/dataset.yaml" ] || "$floc" synth dataset --config "$here/experiments/data/repetition.yaml" \
    --set "layout.repetition=$rep" --out "$data"
  for src in none truth; do
    oracle "$data/synth_f" test "$out/eval/oracle_${src}_$rep.json" --set "room_prior.source=$src" --set "room_prior.eps=$chosen"
    for s in $(seq 0 $((seeds - 1))); do
      o="$out/eval/f3loc_s_${src}$(tag "$s")_$rep.json"
      [ -f "$o" ] || "$floc" eval --config "$run/configs/model/f3loc_s$(tag "$s").yaml" \
        --checkpoint "$run/models/f3loc_s$(tag "$s")/best.pt" --dataset "$data/synth_f" --split test \
        --set localization.room_prior.source=$src --set "localization.room_prior.eps=$chosen" --out "$o" > /dev/null
    done
  done
  cat >> "$spec.tmp" <<YAML
rep_$rep:
  title: "Room prior at layout.repetition $rep (synth_f test floors of experiments/data/repetition.yaml)"
  kind: recall
  sets: {f: "synth_f at repetition $rep"}
  rows:
    - {id: oracle, method: "Oracle (ground-truth depths; $cols columns)", result: "eval/oracle_none_$rep.json"}
    - {id: oracle_prior, method: "Oracle + room prior (true type)", result: "eval/oracle_truth_$rep.json"}
    - {id: f3loc_s, method: "F3Loc_s", result: "eval/f3loc_s_none{seed}_$rep.json"}
    - {id: f3loc_s_prior, method: "F3Loc_s + room prior (true type)", result: "eval/f3loc_s_truth{seed}_$rep.json"}
  comparisons: [[oracle_prior, oracle], [f3loc_s_prior, f3loc_s]]
YAML
done
mv "$spec.tmp" "$spec"
"$floc" tables --spec "$spec" --run "$out" --seeds "$seeds" --strict
# The figure's CSV from the tables' long form: seeded rows mean ± std, single runs Wilson.
python3 - "$out" > "$out/repetition.csv.tmp" <<'PY'
import csv, math, sys
out = sys.argv[1]
print("x,series,mean,low,high,seeds,n")
for rep in ("0", "0.5", "1"):
    for r in csv.DictReader(open(f"{out}/tables/rep_{rep}.csv")):
        if r["metric"] != "recall_1m":
            continue
        m, n, k = float(r["mean"]) / 100, int(r["n"]), int(r["seeds"])
        if k > 1:
            sd = float(r["std"]) / 100
            lo, hi = max(0.0, m - sd), min(1.0, m + sd)
        else:
            z = 1.959963984540054
            c = (m + z * z / (2 * n)) / (1 + z * z / n)
            h = z * math.sqrt(m * (1 - m) / n + z * z / (4 * n * n)) / (1 + z * z / n)
            lo, hi = c - h, c + h
        print(f"{rep},{r['method']},{m:.6g},{min(lo, m):.6g},{max(hi, m):.6g},{k},{n}")
PY
mv "$out/repetition.csv.tmp" "$out/repetition.csv"
"$floc" figure-bands --csv "$out/repetition.csv" --out "$out/repetition.png" \
  --title "R@1 m on 12 new synth_f test floors against layout.repetition (models trained at 0.5)" \
  --x-label "layout.repetition" --y-label "R@1 m (%)"
echo "room_prior_sweep.sh: $out/repetition.csv, $out/repetition.png, $out/tables/"
