#!/usr/bin/env bash
# Why the multi-view rows trail the single-frame net on the bench: short experiments on the bench
# data, one seed each, printed as one table (scripts/mv_diagnosis.py). Needs the bench's data and
# its F3Loc_s run (scripts/reproduce.sh --preset bench --only table1 makes both).
#
#   scripts/mv_diagnosis.sh [RUN_DIR] [OUT_DIR]      (defaults runs/bench, RUN_DIR/mvdiag)
#
# Stages (each skipped when its output exists, so an interrupted run resumes):
#   m_s8   F3Loc_m as the bench trains it (stride 8, 20 columns)
#   m_s4   the same net at stride 4 (trunk to layer1, 40 columns; F3Loc's own multi-view trunk)
#   f_s8   F3Loc_f over F3Loc_s and m_s8
#   f_s4   F3Loc_f over F3Loc_s and m_s4
# then every model evaluated on the test floors of synth_f and synth_g with --dump-columns (and the
# multi-view nets with --sources-at-reference), and the geometry of the chunks
# (scripts/mv_geometry.py). Environment: FLOC_BIN (default build/floc/cli/floc), PYTHON.
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-runs/bench}
out=${2:-$run/mvdiag}
floc=${FLOC_BIN:-build/floc/cli/floc}
py=${PYTHON:-python3}
cfg=$run/configs/model
for f in "$cfg/f3loc_m.yaml" "$cfg/f3loc_f.yaml" "$cfg/f3loc_s.yaml" "$run/models/f3loc_s/best.pt"; do
  [[ -f $f ]] || { echo "mv_diagnosis.sh: $f missing (run the bench's table1 first)" >&2; exit 1; }
done
[[ -x $floc ]] || { echo "mv_diagnosis.sh: no floc binary at $floc (set FLOC_BIN)" >&2; exit 1; }
mkdir -p "$out"

train() {  # name config [--set ...]
  local name=$1 config=$2
  shift 2
  if [[ -f $out/$name/summary.json ]]; then echo "[skip] train $name"; return; fi
  echo "[run ] train $name"
  local resume=()
  [[ -f $out/$name/last.pt ]] && resume=(--resume)
  "$floc" train --config "$config" --out "$out/$name" "${resume[@]}" "$@" > "$out/$name.train.log" 2>&1 ||
    { tail -20 "$out/$name.train.log" >&2; exit 1; }
}
evaluate() {  # name config checkpoint [--set ...]
  local name=$1 config=$2 ckpt=$3
  shift 3
  for s in f g; do
    local res=$out/eval_${name}_$s.json
    if [[ -f $res ]]; then echo "[skip] eval $name $s"; continue; fi
    echo "[run ] eval $name $s"
    "$floc" eval --config "$config" --checkpoint "$ckpt" --dataset "$run/data/synth_$s" \
      --out "$res.tmp" --dump-columns "$out/columns_${name}_$s.csv" "$@" > "$out/eval_${name}_$s.log" 2>&1 ||
      { tail -20 "$out/eval_${name}_$s.log" >&2; exit 1; }
    mv "$res.tmp" "$res"
  done
}
posefree() {  # name config checkpoint [--set ...]
  local name=$1 config=$2 ckpt=$3
  shift 3
  local res=$out/posefree_${name}_f.json
  if [[ -f $res ]]; then echo "[skip] posefree $name"; return; fi
  echo "[run ] posefree $name"
  "$floc" eval --config "$config" --checkpoint "$ckpt" --sources-at-reference --out "$res.tmp" "$@" \
    > "$out/posefree_$name.log" 2>&1 || { tail -20 "$out/posefree_$name.log" >&2; exit 1; }
  mv "$res.tmp" "$res"
}

s4=(--set model.mv.trunk.last_layer=1)
train m_s8 "$cfg/f3loc_m.yaml"
train m_s4 "$cfg/f3loc_m.yaml" "${s4[@]}"
train f_s8 "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s8/best.pt"
train f_s4 "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s4/best.pt" "${s4[@]}"
evaluate s "$cfg/f3loc_s.yaml" "$run/models/f3loc_s/best.pt"
evaluate m_s8 "$cfg/f3loc_m.yaml" "$out/m_s8/best.pt"
evaluate m_s4 "$cfg/f3loc_m.yaml" "$out/m_s4/best.pt" "${s4[@]}"
evaluate f_s8 "$cfg/f3loc_f.yaml" "$out/f_s8/best.pt" --set "model.mv_checkpoint=$out/m_s8/best.pt"
evaluate f_s4 "$cfg/f3loc_f.yaml" "$out/f_s4/best.pt" --set "model.mv_checkpoint=$out/m_s4/best.pt" \
  "${s4[@]}"
posefree m_s8 "$cfg/f3loc_m.yaml" "$out/m_s8/best.pt"
posefree m_s4 "$cfg/f3loc_m.yaml" "$out/m_s4/best.pt" "${s4[@]}"
if [[ ! -f $out/geometry.txt ]]; then
  "$py" scripts/mv_geometry.py "$run/data/synth_f" "$run/data/synth_g" --columns 20,40,80,160 \
    > "$out/geometry.txt.tmp" && mv "$out/geometry.txt.tmp" "$out/geometry.txt"
fi
"$py" scripts/mv_diagnosis.py "$out"
