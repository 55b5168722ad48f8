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
#   m_s4d  stride 4 by dilation: the trunk to layer2 with layer2 dilated instead of strided (40
#          columns from layer2's features)
#   m_s8_half  m_s8 on half the training floors, each chunk twice (the same steps): how much the
#          multi-view net gains from more chunks (it has one labelled view per chunk, F3Loc_s four)
#   f_s8   F3Loc_f over F3Loc_s and m_s8
#   f_s4   F3Loc_f over F3Loc_s and m_s4 (f_s4d: over m_s4d)
#   f_s8_g F3Loc_f over F3Loc_s and m_s8 with the selector trained on synth_g (whose in-place
#          turns give the multi-view net no baseline; synth_f's chunks always move)
#   more   m_s8 trained on four times the chunks of the same floors (experiments/data/
#          mv_more.yaml), tested on the bench's test sets
#   more_s F3Loc_s trained on the same four times the chunks (s_more: whether the single-frame
#          net gains as much, the comparison at equal data) and F3Loc_f over s_more and
#          m_s8_more (f_more)
#   320    m_s4 (F3Loc's own multi-view trunk, to layer1) on the same chunks rendered at
#          320 x 240 (80 columns; experiments/data/mv_320.yaml), F3Loc_s tested there on its own
#          160 x 120 input (images.resize)
#   wide   m_s8 trained and tested on synth_f with the views twice as far apart
#          (experiments/data/mv_wide.yaml, the same floors), F3Loc_s tested there as it is
# then every model evaluated on the test floors of synth_f and synth_g with --dump-columns (and the
# multi-view nets with --sources-at-reference), the ground-truth-depth oracle at each column
# count, and the geometry of the chunks (scripts/mv_geometry.py). Environment: FLOC_BIN (default
# build/floc/cli/floc), PYTHON, STAGES (default "bench more 320 wide": which groups to run;
# more_s only when named).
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
# The geometry stage at the end (run where $out/geometry.json is absent, which nothing before it
# writes) needs NumPy for scripts/mv_geometry.py: installed up front by setup.sh (Debian's
# python3-numpy, for the system python3), so that it cannot fail after the trainings.
if [[ ! -f $out/geometry.json ]] && ! "$py" -c 'import numpy' 2>/dev/null; then
  scripts/setup.sh --deps-only --package python3-numpy || true
  if ! "$py" -c 'import numpy' 2>/dev/null; then
    echo "mv_diagnosis.sh: $py has no NumPy (Debian's python3-numpy serves /usr/bin/python3:" \
      "set PYTHON=/usr/bin/python3, or install NumPy for $py)" >&2
    exit 1
  fi
fi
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
evaluate() {  # name config checkpoint [--set ...]; SETS="f g" (names) and SET_DIRS (folders)
  local name=$1 config=$2 ckpt=$3 i=0
  shift 3
  local sets=(${SETS:-f g}) dirs=(${SET_DIRS:-$run/data/synth_f $run/data/synth_g})
  for s in "${sets[@]}"; do
    local res=$out/eval_${name}_$s.json dir=${dirs[$i]}
    i=$((i + 1))
    if [[ -f $res ]]; then echo "[skip] eval $name $s"; continue; fi
    echo "[run ] eval $name $s"
    "$floc" eval --config "$config" --checkpoint "$ckpt" --dataset "$dir" \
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

oracle_at() {  # name set_dir columns: ground-truth depth at that column count
  local res=$out/oracle_$1.json
  if [[ -f $res ]]; then echo "[skip] oracle $1"; return; fi
  echo "[run ] oracle $1"
  "$floc" eval-oracle --config experiments/oracle/default.yaml --dataset "$2" --split test \
    --depth-source map --set "depth_columns=$3" --out "$res.tmp" > "$out/oracle_$1.log" 2>&1 ||
    { tail -20 "$out/oracle_$1.log" >&2; exit 1; }
  mv "$res.tmp" "$res"
}
data() {  # name preset: a set of the bench's floors (floc synth dataset)
  if [[ -f $run/data_$1/dataset.yaml ]]; then echo "[skip] data $1"; return; fi
  echo "[run ] data $1"
  "$floc" synth dataset --config "$2" --out "$run/data_$1" > "$out/data_$1.log" 2>&1 ||
    { tail -20 "$out/data_$1.log" >&2; exit 1; }
}
want() { [[ " ${STAGES:-bench more 320 wide} " == *" $1 "* ]]; }

s4=(--set model.mv.trunk.last_layer=1)
s4d=(--set "model.mv.trunk.dilate=[true, false, false]")
if want bench; then
  train m_s8 "$cfg/f3loc_m.yaml"
  train m_s4 "$cfg/f3loc_m.yaml" "${s4[@]}"
  train m_s4d "$cfg/f3loc_m.yaml" "${s4d[@]}"
  train m_s8_half "$cfg/f3loc_m.yaml" --set dataset.train_floor_fraction=0.5 --set dataset.train_repeat=2
  train f_s8 "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s8/best.pt"
  train f_s4 "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s4/best.pt" "${s4[@]}"
  train f_s4d "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s4d/best.pt" "${s4d[@]}"
  train f_s8_g "$cfg/f3loc_f.yaml" --set "model.mv_checkpoint=$out/m_s8/best.pt" \
    --dataset "$run/data/synth_g"
  evaluate s "$cfg/f3loc_s.yaml" "$run/models/f3loc_s/best.pt"
  evaluate m_s8 "$cfg/f3loc_m.yaml" "$out/m_s8/best.pt"
  evaluate m_s4 "$cfg/f3loc_m.yaml" "$out/m_s4/best.pt" "${s4[@]}"
  evaluate f_s8 "$cfg/f3loc_f.yaml" "$out/f_s8/best.pt" --set "model.mv_checkpoint=$out/m_s8/best.pt"
  evaluate f_s4 "$cfg/f3loc_f.yaml" "$out/f_s4/best.pt" --set "model.mv_checkpoint=$out/m_s4/best.pt" \
    "${s4[@]}"
  evaluate m_s4d "$cfg/f3loc_m.yaml" "$out/m_s4d/best.pt" "${s4d[@]}"
  evaluate m_s8_half "$cfg/f3loc_m.yaml" "$out/m_s8_half/best.pt"
  evaluate f_s4d "$cfg/f3loc_f.yaml" "$out/f_s4d/best.pt" --set "model.mv_checkpoint=$out/m_s4d/best.pt" \
    "${s4d[@]}"
  evaluate f_s8_g "$cfg/f3loc_f.yaml" "$out/f_s8_g/best.pt" \
    --set "model.mv_checkpoint=$out/m_s8/best.pt"
  posefree m_s8 "$cfg/f3loc_m.yaml" "$out/m_s8/best.pt"
  posefree m_s4 "$cfg/f3loc_m.yaml" "$out/m_s4/best.pt" "${s4[@]}"
  posefree m_s4d "$cfg/f3loc_m.yaml" "$out/m_s4d/best.pt" "${s4d[@]}"
  for c in 20 40; do
    oracle_at "${c}_f" "$run/data/synth_f" $c
    oracle_at "${c}_g" "$run/data/synth_g" $c
  done
fi
if want more; then
  data mv_more experiments/data/mv_more.yaml
  train m_s8_more "$cfg/f3loc_m.yaml" --dataset "$run/data_mv_more/synth_f"
  evaluate m_s8_more "$cfg/f3loc_m.yaml" "$out/m_s8_more/best.pt"
fi
if want more_s; then
  data mv_more experiments/data/mv_more.yaml
  train s_more "$cfg/f3loc_s.yaml" --dataset "$run/data_mv_more/synth_f"
  evaluate s_more "$cfg/f3loc_s.yaml" "$out/s_more/best.pt"
  [[ -f $out/m_s8_more/best.pt ]] || { echo "mv_diagnosis.sh: more_s needs the more stage's m_s8_more" >&2; exit 2; }
  more_f=(--set "model.mono_checkpoint=$out/s_more/best.pt" --set "model.mv_checkpoint=$out/m_s8_more/best.pt")
  train f_more "$cfg/f3loc_f.yaml" --dataset "$run/data_mv_more/synth_f" "${more_f[@]}"
  evaluate f_more "$cfg/f3loc_f.yaml" "$out/f_more/best.pt" "${more_f[@]}"
fi
if want 320; then
  data mv_320 experiments/data/mv_320.yaml
  hd=$run/data_mv_320/synth_f
  big=(--set images.width=320 --set images.height=240)
  train m320_s4 "$cfg/f3loc_m.yaml" --dataset "$hd" "${s4[@]}" "${big[@]}"
  SETS=320 SET_DIRS=$hd evaluate s "$cfg/f3loc_s.yaml" "$run/models/f3loc_s/best.pt" \
    --set images.resize=true
  SETS=320 SET_DIRS=$hd evaluate m320_s4 "$cfg/f3loc_m.yaml" "$out/m320_s4/best.pt" "${s4[@]}" \
    "${big[@]}"
  oracle_at 80_320 "$hd" 80
fi
if want wide; then
  data mv_wide experiments/data/mv_wide.yaml
  wd=$run/data_mv_wide/synth_f
  train m_s8_wide "$cfg/f3loc_m.yaml" --dataset "$wd"
  SETS=wide SET_DIRS=$wd evaluate s "$cfg/f3loc_s.yaml" "$run/models/f3loc_s/best.pt"
  SETS=wide SET_DIRS=$wd evaluate m_s8_wide "$cfg/f3loc_m.yaml" "$out/m_s8_wide/best.pt"
  oracle_at 20_wide "$wd" 20
fi
if [[ ! -f $out/geometry.json ]]; then
  sets=("$run/data/synth_f" "$run/data/synth_g")
  [[ -f $run/data_mv_wide/dataset.yaml ]] && sets+=("$run/data_mv_wide/synth_f")
  # (two commands, not an && list: set -e stops the script where the geometry fails)
  "$py" scripts/mv_geometry.py "${sets[@]}" --columns 20,40,80,160 --json "$out/geometry.json" \
    > "$out/geometry.txt.tmp"
  mv "$out/geometry.txt.tmp" "$out/geometry.txt"
fi
# The page and the README block; the JSON results archived beside the page (the dumps stay in
# the run folder: columns_summary.json keeps what the page reads from them).
"$py" scripts/mv_diagnosis.py "$out" > /dev/null
mkdir -p docs/results/bench/mvdiag
cp "$out"/*.json docs/results/bench/mvdiag/
"$py" scripts/mv_diagnosis.py docs/results/bench/mvdiag --page docs/results/bench/mv_diagnosis.md \
  --readme README.md
