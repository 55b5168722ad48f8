#!/usr/bin/env bash
# eps and beta of the room prior fed by an image classifier, chosen on the validation split:
# seed 0's classifiers (linear on F3Loc_s's trunk; clusters of the room style encoder, the room
# discriminator, with Ours_s's depths), each (eps, beta) of the grid evaluated on synth_f and
# synth_g val; classifier_selection.csv, and per classifier the pair at the best mean validation
# R@1 m (ties: the larger eps, then the smaller beta: the weaker prior), which reproduce.sh's
# ROOM_CLS_* and ROOM_DISC_* are set to.
# Usage: scripts/room_classifier_sweep.sh RUN_DIR OUT_DIR
#   RUN_DIR: e.g. runs/bench (data/, configs/, models/f3loc_s, models/ours_s, pretrain/room_style);
#   OUT_DIR: where the CSV and the validation results go (docs/results/bench/room_prior)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
floc="${FLOC_BIN:-$here/build/floc/cli/floc}"
[ $# -ge 2 ] || { echo "usage: room_classifier_sweep.sh RUN_DIR OUT_DIR" >&2; exit 2; }
run="$1" out="$2"
for f in "$run/models/f3loc_s/best.pt" "$run/models/ours_s/best.pt" "$run/pretrain/room_style/encoder.pt"; do
  [ -f "$f" ] || { echo "room_classifier_sweep.sh: $f missing (scripts/reproduce.sh --preset bench makes it)" >&2; exit 2; }
done
EPS_GRID=(0.03 0.1 0.3 0.6 0.8 0.9)
BETA_GRID=(0.25 0.5 1 2)
cls="$run/room_classifier_sweep"
mkdir -p "$out/eval" "$cls"
# The classifiers, as reproduce.sh makes them for seed 0.
[ -f "$cls/linear_f3loc_s/summary.json" ] || "$floc" room-classifier \
  --config "$here/experiments/room_classifier/linear.yaml" --out "$cls/linear_f3loc_s" \
  --dataset "$run/data/synth_f" --set "encoder.config=$run/configs/model/f3loc_s.yaml" \
  --set "encoder.checkpoint=$run/models/f3loc_s/best.pt" > /dev/null
[ -f "$cls/clusters_room_style/summary.json" ] || "$floc" room-classifier \
  --config "$here/experiments/room_classifier/clusters.yaml" --out "$cls/clusters_room_style" \
  --dataset "$run/data/synth_f" --set "encoder.path=$run/pretrain/room_style/encoder.pt" > /dev/null
value() { sed -n "s/^ *\"$2\": *\([-0-9.e]*\).*/\1/p" "$1" | head -n 1; }
sel="$out/classifier_selection.csv"
echo "classifier,model,set,eps,beta,n,recall_1m" > "$sel.tmp"
for pair in linear_f3loc_s:f3loc_s clusters_room_style:ours_s; do
  c="${pair%%:*}" model="${pair#*:}"
  for set in f g; do
    for eps in "${EPS_GRID[@]}"; do
      for beta in "${BETA_GRID[@]}"; do
        o="$out/eval/val_${c}_${eps}_${beta}_$set.json"
        [ -f "$o" ] || "$floc" eval --config "$run/configs/model/$model.yaml" \
          --checkpoint "$run/models/$model/best.pt" --dataset "$run/data/synth_$set" --split val \
          --set localization.room_prior.source=classifier \
          --set "localization.room_prior.classifier=$cls/$c" \
          --set "localization.room_prior.eps=$eps" --set "localization.room_prior.beta=$beta" \
          --out "$o" > /dev/null
        echo "$c,$model,$set,$eps,$beta,$(value "$o" n),$(value "$o" recall_1m)" >> "$sel.tmp"
      done
    done
  done
done
mv "$sel.tmp" "$sel"
for c in linear_f3loc_s clusters_room_style; do
  chosen=$(awk -F, -v c="$c" '
    NR > 1 && $1 == c { k = $4 "," $5; s[k] += $7; n[k]++ }
    END {
      best = -1
      for (k in s) {
        m = s[k] / n[k]; split(k, p, ",")
        better = m > best + 1e-12 || (m > best - 1e-12 && (p[1] + 0 > be + 0 || (p[1] + 0 == be + 0 && p[2] + 0 < bb + 0)))
        if (better) { best = m; be = p[1]; bb = p[2] }
      }
      printf "eps %s beta %s (mean validation R@1 m %.4f)", be, bb, best
    }' "$sel")
  echo "room_classifier_sweep.sh: $c: $chosen ($sel)"
done
