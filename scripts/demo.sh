#!/usr/bin/env bash
# The main job end to end on the built-in default: writes the small built-in benchmark (two
# floors with rooms, Gibson layout), computes each floor's DESDF, localizes ground-truth-depth
# observations single-frame (histogram argmax and MCL) and tracks trajectories with the
# histogram filter, prints the metrics tables and writes a probability-map PNG.
# Usage: scripts/demo.sh [RUN_DIR]   (default runs/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
run="${1:-$here/runs/demo}"
"$here/scripts/setup.sh" --target floc
floc="$here/build/floc/cli/floc"
cfg="$here/experiments/oracle/default.yaml"
mkdir -p "$run"
start=$(date +%s)

"$floc" builtin-data --out "$run/data" --scenes 2 --chunks 100 --frames 400
"$floc" info --dataset "$run/data/builtin_f"
"$floc" eval-oracle --config "$cfg" --dataset "$run/data/builtin_f" --split test \
  --cache "$run/cache" --out "$run/eval_oracle.json" --table "$run/eval_oracle.md" > /dev/null
"$floc" eval-oracle --config "$cfg" --dataset "$run/data/builtin_f" --split test --method mcl \
  --cache "$run/cache" --out "$run/eval_mcl.json" --table "$run/eval_mcl.md" > /dev/null
"$floc" track-oracle --config "$cfg" --dataset "$run/data/builtin_t" --split test \
  --cache "$run/cache" --out "$run/track_oracle.json" --table "$run/track_oracle.md" \
  --figure "$run/prob_map.png" > /dev/null

echo
echo "Single-frame localization from ground-truth depths (builtin_f, test split, recall in %):"
cat "$run/eval_oracle.md"
tail -n 1 "$run/eval_mcl.md"
echo
echo "Tracking with the histogram filter and ground-truth odometry (builtin_t, pieces of 100 frames, %):"
cat "$run/track_oracle.md"
echo
echo "results:         $run/{eval_oracle,eval_mcl,track_oracle}.json"
echo "probability map: $run/prob_map.png"
echo "demo finished in $(( $(date +%s) - start )) s (after the build)"
