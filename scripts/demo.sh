#!/usr/bin/env bash
# The method end to end on the tiny synthetic preset: generate floors with styled rooms and
# navigation episodes, pre-train the room style encoder (cleaning, constraints, InfoMap
# pseudo-labels), fine-tune the single-frame localizer from it (Ours_s) and from scratch
# (F3Loc_s) with the same budget and seed, evaluate both, track one trajectory with each, and
# print the tables and the figures' paths. Sizes are a smoke demo (minutes on 2 cores), not the
# benchmark: scripts/reproduce.sh --preset bench gives the numbers of the README.
# Usage: scripts/demo.sh [RUN_DIR]   (default runs/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
run="${1:-$here/runs/demo}"
cd "$here"
"$here/scripts/setup.sh" --target floc
floc="$here/build/floc/cli/floc"
mkdir -p "$run"
start=$(date +%s)
data="$run/data"
[ -f "$data/dataset.yaml" ] || "$floc" synth dataset --config experiments/data/tiny.yaml --out "$data"

echo "== room style pre-training"
[ -f "$run/pretrain/summary.json" ] || "$floc" pretrain --config experiments/pretrain/tiny_pretrain.yaml --out "$run/pretrain" \
  --set "data.episodes=$data/episodes" --set "data.split_file=$data/synth_f/split.yaml" --set train.epochs=4

# The single-frame variant on the CPU preset; Ours_s differs from F3Loc_s only in its trunk's
# initialization (the encoder just pre-trained) and its label.
cfg="$run/mono.yaml"
printf 'base: [%s, %s]\n' "$here/experiments/presets/cpu/model.yaml" "$here/experiments/models/mono.yaml" > "$cfg"
budget=(--set "dataset.path=$data/synth_f" --set train.epochs=3 --set train.val_recall=false)
for m in f3loc_s ours_s; do
  extra=()
  [ "$m" = ours_s ] && extra=(--set method=Ours_s --set "model.trunk_init=$run/pretrain/encoder.pt")
  echo "== fine-tune $m"
  [ -f "$run/$m/summary.json" ] || "$floc" train --config "$cfg" --out "$run/$m" "${budget[@]}" "${extra[@]}"
  "$floc" eval --config "$cfg" --checkpoint "$run/$m/best.pt" --split test --dataset "$data/synth_g" \
    --out "$run/eval_$m.json" --table "$run/eval_$m.md" "${budget[@]}" "${extra[@]}" > /dev/null
  "$floc" track --config "$cfg" --checkpoint "$run/$m/best.pt" --split test --dataset "$data/synth_t" --traj-len 50 \
    --out "$run/track_$m.json" --table "$run/track_$m.md" --figure "$run/track_$m.png" "${budget[@]}" "${extra[@]}" > /dev/null
done

"$floc" figure-compare --image "$run/track_f3loc_s.png" --label F3Loc_s --image "$run/track_ours_s.png" --label Ours_s \
  --out "$run/maps_f3loc_vs_ours.png" > /dev/null
"$floc" figure-history --track "$run/track_f3loc_s.json" --track "$run/track_ours_s.json" --out "$run/history_recall.png" > /dev/null

echo
echo "Room style pre-training (cluster purity and NMI against the hidden rooms, per epoch):"
cut -d, -f1-6 "$run/pretrain/metrics.csv" | column -t -s,
echo
echo "Single-frame localization on synth_g (test split, recall in %):"
cat "$run/eval_f3loc_s.md"
tail -n 1 "$run/eval_ours_s.md"
echo
echo "Tracking with the histogram filter on synth_t (pieces of 50 frames, %):"
cat "$run/track_f3loc_s.md"
tail -n 1 "$run/track_ours_s.md"
echo
echo "figures: $run/pretrain/purity.png (purity per epoch), $run/pretrain/cleaning.png (dropped / kept),"
echo "         $run/maps_f3loc_vs_ours.png (likelihood and posterior after 1, 10, 20 and 47 frames, F3Loc_s beside Ours_s),"
echo "         $run/history_recall.png (tracking recall vs accuracy threshold after 1, 5, 10, 20 frames)"
echo "demo finished in $(( $(date +%s) - start )) s (after the build)"
