#!/usr/bin/env bash
# Reproduces the paper's Tables 1, 2, 3, 5 and 6 from the YAML configs: data generation (or
# your data), room style pre-trainings and ablations, F3Loc / Ours fine-tunings, evaluations,
# tracking, then runs/<preset>/tables/table*.md + .csv beside the paper's numbers.
# Work whose output exists is skipped (each stage's output is written atomically, and training
# resumes from last.pt), so an interrupted run continues where it stopped.
#
# Usage: scripts/reproduce.sh [--preset tiny|bench|paper] [--only table1,table2,...]
#                             [--data DIR] [--runs DIR]
#   --preset  tiny: CI smoke (minutes); bench: this 2-core machine (< 2 h); paper: the paper's settings
#   --only    a comma-separated subset of the tables of experiments/tables.yaml (default: all)
#   --data    an existing data folder (gibson_f/g/t or synth_f/g/t, episodes/); default: generate
#   --runs    where runs go (default runs/); outputs in <runs>/<preset>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
preset=bench only="" data="" runs=runs
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --data) data="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
preset_file="experiments/presets/$preset.sh"
[ -f "$preset_file" ] || { echo "reproduce.sh: unknown preset '$preset' (no $preset_file)" >&2; exit 2; }
if [ -n "$data" ] && [ ! -d "$data" ]; then
  echo "reproduce.sh: data folder '$data' does not exist" >&2
  exit 2
fi
# shellcheck source=/dev/null
source "$preset_file"
R="$runs/$preset"
# FLOC_BIN: an already built floc binary (e.g. a copy, so that rebuilding does not touch a long run).
if [ -n "${FLOC_BIN:-}" ]; then
  floc="$FLOC_BIN"
else
  "$here/scripts/setup.sh" --target floc
  floc="$here/build/floc/cli/floc"
fi
# The tables: experiments/tables.yaml is the one list.
tables=$("$floc" tables --list | paste -sd ' ' -)
[ -n "$only" ] || only=$(echo $tables | tr ' ' ',')
for t in ${only//,/ }; do
  [[ " $tables " == *" $t "* ]] || { echo "reproduce.sh: unknown table '$t' in --only (tables: $tables)" >&2; exit 2; }
done
mkdir -p "$R/eval" "$R/figures" "$R/logs"
start=$(date +%s)
stages="$R/stages.tsv"
[ -f "$stages" ] || printf 'stage\tseconds\n' > "$stages"

# stage NAME OUTPUT CMD...: runs CMD unless OUTPUT exists; logs to logs/NAME.log and times it.
declare -A seen=()
stage() {
  local name="$1" out="$2"
  shift 2
  if [ -e "$out" ]; then
    [ -n "${seen[$name]:-}" ] || echo "[skip] $name (have $out)"
    seen[$name]=1
    return 0
  fi
  echo "[run ] $name"
  local t0
  t0=$(date +%s)
  if ! "$@" > "$R/logs/$name.log" 2>&1; then
    echo "reproduce.sh: stage '$name' failed; last lines of $R/logs/$name.log:" >&2
    tail -n 15 "$R/logs/$name.log" >&2
    exit 1
  fi
  local dt=$(( $(date +%s) - t0 ))
  printf '%s\t%s\n' "$name" "$dt" >> "$stages"
  echo "       $name: ${dt} s"
}

# Data: generated for synthetic presets, or the given folder.
if [ -z "$data" ]; then
  D="$R/data"
  stage data "$D/dataset.yaml" "$floc" synth dataset --config "$DATA_CONFIG" --out "$D"
else
  D="$data"
fi
prefix=synth
[ -d "$D/gibson_f" ] && prefix=gibson
SF="$D/${prefix}_f" SG="$D/${prefix}_g" ST="$D/${prefix}_t" SS="$D/${prefix}_s3d"
for s in "$SF" "$SG"; do [ -d "$s" ] || { echo "reproduce.sh: $s does not exist" >&2; exit 2; }; done

# The runs (experiments/runs.yaml) composed for this preset: CFG[kind/name] is the config,
# NEEDS[kind/name] the runs that must finish first.
declare -A CFG=() NEEDS=()
while IFS=$'\t' read -r kind name cfg needs; do
  CFG[$kind/$name]="$cfg"
  NEEDS[$kind/$name]="${needs//,/ }"
done < <("$floc" plan --preset-dir "$PRESET_DIR" --run "$R" --out "$R/configs" \
           --set-dir "f=$SF" --set-dir "g=$SG" --set-dir "t=$ST" --set-dir "s3d=$SS" \
           --set-dir "episodes=$D/episodes")
cfg_of() {  # cfg_of KIND/NAME -> its composed config, or an error naming it
  [ -n "${CFG[$1]:-}" ] || { echo "reproduce.sh: experiments/runs.yaml has no run $1" >&2; exit 2; }
  echo "${CFG[$1]}"
}
needs() {  # needs KIND/NAME: runs what it needs first
  local n
  for n in ${NEEDS[$1]}; do
    [ "$n" = - ] && continue
    case "$n" in pretrain/*) pretrain "${n#pretrain/}" ;; model/*) train "${n#model/}" ;; esac
  done
}

pretrain() {  # pretrain NAME
  local cfg
  cfg=$(cfg_of "pretrain/$1")
  [ -f "$D/episodes/captures.csv" ] || { echo "reproduce.sh: $D/episodes/captures.csv does not exist (pre-training images)" >&2; exit 2; }
  stage "pretrain_$1" "$R/pretrain/$1/summary.json" "$floc" pretrain --config "$cfg" --out "$R/pretrain/$1" \
    "${PRETRAIN_SET[@]}"
}
train() {  # train NAME (after what it needs)
  local cfg resume=()
  needs "model/$1"
  cfg=$(cfg_of "model/$1")
  [ -f "$R/models/$1/last.pt" ] && resume=(--resume)
  stage "train_$1" "$R/models/$1/summary.json" "$floc" train --config "$cfg" --out "$R/models/$1" \
    "${TRAIN_SET[@]}" "${resume[@]}"
}
set_dir() { case "$1" in f) echo "$SF" ;; g) echo "$SG" ;; s3d) echo "$SS" ;; esac; }  # set_dir f|g|s3d
# evaluate NAME f|g [VARIANT FLAG...]: eval/NAME_SET.json, or with a variant (its FLAGs given to
# floc eval) eval/VARIANT_NAME_SET.json: mcl (MCL on the rays a single-frame NAME predicts for
# each view), posefree (the multi-view diagnostic, every source pose at the reference).
evaluate() {
  local name="$1" s="$2" variant="${3:-}" cfg out
  shift 2
  if [ $# -gt 0 ]; then shift; fi
  out="${variant:+${variant}_}${name}_$s"
  train "$name"
  cfg=$(cfg_of "model/$name")
  stage "eval_$out" "$R/eval/$out.json" "$floc" eval --config "$cfg" --checkpoint "$R/models/$name/best.pt" \
    --split test --dataset "$(set_dir "$s")" --out "$R/eval/$out.json" "$@"
}
track() {  # track NAME
  local cfg
  train "$1"
  cfg=$(cfg_of "model/$1")
  stage "track_$1" "$R/eval/track_$1.json" "$floc" track --config "$cfg" --checkpoint "$R/models/$1/best.pt" \
    --split test --dataset "$ST" --out "$R/eval/track_$1.json" --figure "$R/figures/track_$1.png" "${TRACK_SET[@]}"
}
oracle() {  # oracle NAME SET_DIR CONFIG [flags]: ground-truth-depth localization
  local name="$1" dir="$2" cfg="$3"
  shift 3
  stage "$name" "$R/eval/$name.json" "$floc" eval-oracle --config "$cfg" --dataset "$dir" \
    --split test --out "$R/eval/$name.json" "$@"
}

# The ground-truth-depth oracle at the column count a model outputs (what its rays can reach):
# oracle_cols NAME MODEL f|g, after MODEL's evaluation on that set.
oracle_cols() {
  local json="$R/eval/$2_$3.json" cols
  cols=$(sed -n 's/^ *"columns": *\([0-9]*\).*/\1/p' "$json")
  [ -n "$cols" ] || { echo "reproduce.sh: $json has no 'columns'" >&2; exit 1; }
  oracle "$1_$3" "$(set_dir "$3")" experiments/oracle/default.yaml --depth-source map --set "depth_columns=$cols"
}

# The no-image baseline at MODEL's column count: the per-column mean depth of the training
# split for every frame (constant NAME MODEL f|g).
constant() {
  local cfg
  cfg=$(cfg_of "model/$2")
  stage "$1_$3" "$R/eval/$1_$3.json" "$floc" eval --config "$cfg" --constant-depth \
    --split test --dataset "$(set_dir "$3")" --out "$R/eval/$1_$3.json"
}

want() { [[ ",$only," == *",$1,"* ]]; }
if want table1; then
  oracle mcl_f "$SF" experiments/oracle/default.yaml --method mcl
  oracle mcl_g "$SG" experiments/oracle/default.yaml --method mcl
  for m in f3loc_s ours_s f3loc_m ours_m f3loc_f ours_f simclr_s depth_align_s; do evaluate "$m" f; evaluate "$m" g; done
  for s in f g; do
    oracle_cols oracle_mono_cols f3loc_s "$s"; oracle_cols oracle_mv_cols f3loc_m "$s"
    constant constant_mono f3loc_s "$s"
    evaluate f3loc_s "$s" mcl --set localization.method=mcl
    for m in f3loc_m ours_m; do evaluate "$m" "$s" posefree --sources-at-reference; done
  done
fi
if want table2; then
  [ -d "$ST" ] || { echo "reproduce.sh: $ST does not exist (tracking set)" >&2; exit 2; }
  stage track_oracle "$R/eval/track_oracle.json" "$floc" track-oracle --config experiments/oracle/default.yaml \
    --dataset "$ST" --split test --out "$R/eval/track_oracle.json" "${TRACK_SET[@]}"
  track f3loc_s
  track ours_s
  track depth_align_s
  # Figure 3 (recall vs threshold per history length) and Figures 1 / 5 (F3Loc beside Ours).
  "$floc" figure-history --track "$R/eval/track_f3loc_s.json" --track "$R/eval/track_ours_s.json" \
    --track "$R/eval/track_depth_align_s.json" --track "$R/eval/track_oracle.json" --out "$R/figures/figure3_history.png"
  "$floc" figure-compare --image "$R/figures/track_f3loc_s.png" --label "F3Loc_s" \
    --image "$R/figures/track_ours_s.png" --label "Ours_s" --out "$R/figures/figure5_maps.png"
fi
if want table3; then
  if [ -d "$SS" ]; then
    oracle oracle_s3d "$SS" experiments/oracle/s3d.yaml
    oracle mcl_s3d "$SS" experiments/oracle/s3d.yaml --method mcl
    # Single-frame models trained on the Structured3D layout (Ours_s from the Gibson-layout
    # pre-training); MCL on F3Loc_s's rays of each frame.
    for m in s3d_f3loc_s s3d_ours_s; do evaluate "$m" s3d; done
    evaluate s3d_f3loc_s s3d mcl --set localization.method=mcl
  else
    echo "[note] $SS does not exist: Table 3 rows say 'not run'"
  fi
fi
if want table5; then
  for m in ours_s ours_s_clean_only ours_s_refine_only ours_s_neither; do evaluate "$m" g; done
  constant constant_mono f3loc_s g
fi
if want table6; then
  for m in f3loc_s simclr_s depth_align_s ours_s; do evaluate "$m" g; done
  constant constant_mono f3loc_s g
fi

strict=()
[ "$preset" = tiny ] && strict=(--strict)
"$floc" tables --run "$R" "${strict[@]}"
for p in "$R"/pretrain/*/purity.png; do [ -f "$p" ] && cp "$p" "$R/figures/purity_$(basename "$(dirname "$p")").png"; done
echo
echo "wall time per stage (s), this and earlier invocations: $stages"
column -t -s $'\t' "$stages" 2>/dev/null || cat "$stages"
echo "tables: $R/tables/{${tables// /,}}.md (.csv); figures: $R/figures/"
echo "reproduce.sh --preset $preset finished in $(( $(date +%s) - start )) s"
