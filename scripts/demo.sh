#!/usr/bin/env bash
# The method end to end on a small synthetic set (experiments/data/demo.yaml: 8 training floors
# with styled rooms and navigation episodes, 4 test floors), within 10 minutes on 2 cores after
# the build: pre-train the room style encoder (cleaning, constraints, InfoMap pseudo-labels),
# fine-tune the single-frame localizer from it (Ours_s) and from scratch (F3Loc_s) with the same
# budget and seed, evaluate both beside the constant-depth row (no image) and F3Loc_s with the
# room prior at the true room type and fed by a room-type classifier on synth_g, track the
# test trajectories with each, print the tables and the figures' paths, and write
# <RUN_DIR>/summary.json. The benchmark numbers come from scripts/reproduce.sh --preset bench.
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
[ -f "$data/dataset.yaml" ] || "$floc" synth dataset --config experiments/data/demo.yaml --out "$data"

echo "== room style pre-training"
pcfg="$run/pretrain.yaml"
printf 'base: [%s, %s]\n' "$here/experiments/presets/cpu/pretrain.yaml" "$here/experiments/pretrain/room_style.yaml" > "$pcfg"
[ -f "$run/pretrain/summary.json" ] || "$floc" pretrain --config "$pcfg" --out "$run/pretrain" \
  --set "data.episodes=$data/episodes" --set "data.split_file=$data/synth_f/split.yaml" \
  --set train.epochs=3 --set train.steps_per_epoch=30

# The single-frame variant on the CPU preset (every view of every chunk, 20 columns); Ours_s
# differs from F3Loc_s only in its trunk's initialization (the encoder just pre-trained) and its
# label. 4 epochs, the learning rate dropped once after the third.
cfg="$run/mono.yaml"
printf 'base: [%s, %s]\n' "$here/experiments/presets/cpu/model.yaml" "$here/experiments/models/mono.yaml" > "$cfg"
budget=(--set "dataset.path=$data/synth_f" --set train.epochs=4 --set train.min_epochs=4
        --set optim.lr_step_epochs=3)
for m in f3loc_s ours_s; do
  extra=()
  [ "$m" = ours_s ] && extra=(--set method=Ours_s --set "model.trunk_init=$run/pretrain/encoder.pt")
  echo "== fine-tune $m"
  [ -f "$run/$m/summary.json" ] || "$floc" train --config "$cfg" --out "$run/$m" "${budget[@]}" "${extra[@]}"
  "$floc" eval --config "$cfg" --checkpoint "$run/$m/best.pt" --split test --dataset "$data/synth_g" \
    --out "$run/eval_$m.json" --table "$run/eval_$m.md" "${budget[@]}" "${extra[@]}" > /dev/null
  "$floc" track --config "$cfg" --checkpoint "$run/$m/best.pt" --split test --dataset "$data/synth_t" \
    --out "$run/track_$m.json" --table "$run/track_$m.md" --figure "$run/track_$m.png" "${budget[@]}" "${extra[@]}" > /dev/null
done
# The room prior at the true room type (the prior's upper bound; the demo's floors carry
# rooms.png): F3Loc_s's rays with each frame's likelihood multiplied by the room factor, in
# single-frame localization and in tracking.
prior=(--set localization.room_prior.source=truth --set localization.room_prior.eps=0.3)
echo "== F3Loc_s + room prior (true type)"
"$floc" eval --config "$cfg" --checkpoint "$run/f3loc_s/best.pt" --split test --dataset "$data/synth_g" \
  --out "$run/eval_f3loc_s_prior.json" --table "$run/eval_f3loc_s_prior.md" "${budget[@]}" "${prior[@]}" > /dev/null
"$floc" track --config "$cfg" --checkpoint "$run/f3loc_s/best.pt" --split test --dataset "$data/synth_t" \
  --out "$run/track_f3loc_s_prior.json" --table "$run/track_f3loc_s_prior.md" --figure "$run/track_f3loc_s_prior.png" \
  "${budget[@]}" "${prior[@]}" > /dev/null
# The same prior fed by what a deployed system has: a room-type classifier on F3Loc_s's own
# trunk, trained on the map's room labels of the training frames (no image labelled by a
# person); eps and beta as the bench's validation sweep chose them.
echo "== F3Loc_s + room prior (classifier)"
[ -f "$run/room_classifier/summary.json" ] || "$floc" room-classifier \
  --config experiments/room_classifier/linear.yaml --dataset "$data/synth_f" --out "$run/room_classifier" \
  --set "encoder.config=$run/f3loc_s/config.yaml" --set "encoder.checkpoint=$run/f3loc_s/best.pt" > "$run/room_classifier.md"
"$floc" eval --config "$cfg" --checkpoint "$run/f3loc_s/best.pt" --split test --dataset "$data/synth_g" \
  --out "$run/eval_f3loc_s_classifier.json" --table "$run/eval_f3loc_s_classifier.md" "${budget[@]}" \
  --set localization.room_prior.source=classifier --set "localization.room_prior.classifier=$run/room_classifier" \
  --set localization.room_prior.eps=0.8 --set localization.room_prior.beta=0.25 > /dev/null
echo "== constant depth (no image)"
"$floc" eval --config "$cfg" --constant-depth --split test --dataset "$data/synth_g" \
  --out "$run/eval_constant.json" --table "$run/eval_constant.md" "${budget[@]}" > /dev/null

"$floc" figure-compare --image "$run/track_f3loc_s.png" --label F3Loc_s --image "$run/track_ours_s.png" --label Ours_s \
  --out "$run/maps_f3loc_vs_ours.png" > /dev/null
"$floc" figure-compare --image "$run/track_f3loc_s.png" --label "F3Loc_s" \
  --image "$run/track_f3loc_s_prior.png" --label "F3Loc_s + room prior (true type)" \
  --out "$run/maps_room_prior.png" > /dev/null
"$floc" figure-history --track "$run/track_f3loc_s.json" --track "$run/track_ours_s.json" --out "$run/history_recall.png" > /dev/null
"$floc" figure-curves --run "$run/f3loc_s" --run "$run/ours_s" --columns 2 --out "$run/training_curves.png" > /dev/null

# summary.json: recall at 1 m and 0.5 m (fractions) of each row on synth_g's test split.
key() { sed -n "s/^  \"$2\": \([-0-9.e]*\),\{0,1\}$/\1/p" "$1"; }
row() {
  printf '  "%s": {"recall_1m": %s, "recall_0.5m": %s, "n": %s, "floors": %s}' "$1" \
    "$(key "$2" recall_1m)" "$(key "$2" recall_0.5m)" "$(key "$2" n)" "$(key "$2" floors)"
}
{
  echo "{"
  echo '  "dataset": "'"$data/synth_g"'", "split": "test",'
  row F3Loc_s "$run/eval_f3loc_s.json"; echo ","
  row Ours_s "$run/eval_ours_s.json"; echo ","
  row F3Loc_s_room_prior "$run/eval_f3loc_s_prior.json"; echo ","
  row F3Loc_s_room_prior_classifier "$run/eval_f3loc_s_classifier.json"; echo ","
  row constant "$run/eval_constant.json"; echo ","
  echo '  "figures": {"purity": "'"$run/pretrain/purity.png"'", "cleaning": "'"$run/pretrain/cleaning.png"'",'
  echo '              "maps": "'"$run/maps_f3loc_vs_ours.png"'", "history": "'"$run/history_recall.png"'",'
  echo '              "curves": "'"$run/training_curves.png"'", "room_prior": "'"$run/maps_room_prior.png"'"},'
  echo '  "seconds_after_build": '"$(( $(date +%s) - start ))"
  echo "}"
} > "$run/summary.json.tmp"
mv "$run/summary.json.tmp" "$run/summary.json"

echo
echo "Room style pre-training (cluster purity and NMI against the hidden rooms, per epoch):"
cut -d, -f1-6 "$run/pretrain/metrics.csv" | column -t -s,
echo
echo "Single-frame localization on synth_g (test split, recall in %):"
cat "$run/eval_f3loc_s.md"
tail -n 1 "$run/eval_ours_s.md"
tail -n 1 "$run/eval_f3loc_s_prior.md"
tail -n 1 "$run/eval_f3loc_s_classifier.md"
tail -n 1 "$run/eval_constant.md"
echo
echo "The room classifier (trained on the map's room labels of synth_f's training frames; test split):"
cat "$run/room_classifier.md"
echo
echo "Tracking with the histogram filter on synth_t (pieces of 100 frames, %):"
cat "$run/track_f3loc_s.md"
tail -n 1 "$run/track_ours_s.md"
tail -n 1 "$run/track_f3loc_s_prior.md"
echo
echo "figures: $run/pretrain/purity.png (purity per epoch), $run/pretrain/cleaning.png (dropped / kept),"
echo "         $run/maps_f3loc_vs_ours.png (likelihood and posterior, F3Loc_s beside Ours_s),"
echo "         $run/maps_room_prior.png (F3Loc_s's likelihood and posterior along a piece, without and with the room prior),"
echo "         $run/history_recall.png (tracking recall vs accuracy threshold after 1, 5, 10, 20 frames),"
echo "         $run/training_curves.png (val and train loss per epoch of F3Loc_s and Ours_s, 4 epochs; each panel says whether it converged)"
echo "summary: $run/summary.json"
echo "demo finished in $(( $(date +%s) - start )) s (after the build)"
