#!/usr/bin/env bash
# Reproduces the paper's Tables 1, 2, 3, 5 and 6 from the YAML configs: data generation (or
# your data), room style pre-trainings and ablations, F3Loc / Ours fine-tunings, evaluations,
# tracking, then runs/<preset>/tables/table*.md + .csv beside the paper's numbers.
# Work whose output exists is skipped (each stage's output is written atomically, and training
# resumes from last.pt), so an interrupted run continues where it stopped; a stage whose
# command or resolved config changed since its output was made (hashes/<stage>) runs again,
# its old run folder kept beside it as <folder>.stale-<time>.
#
# Usage: scripts/reproduce.sh [--preset tiny|bench|paper] [--only table1,table2,...]
#                             [--seeds N] [--eval-only] [--data DIR] [--runs DIR]
#                             [--archive DIR | --no-archive] [--results GLOB,...]
#   --preset  tiny: CI smoke (minutes); bench: this 2-core machine; paper: the paper's settings
#   --only    a comma-separated subset of the tables of experiments/tables.yaml (default: all)
#   --seeds   training seeds per learned row (default: the preset's SEEDS); seed k > 0 runs
#             are named <run>@k (pre-training and fine-tuning seed both k)
#   --eval-only  train nothing: (re-)make the evaluations of the runs that exist; rows whose
#             runs do not exist say "not run"
#   --data    an existing data folder (gibson_f/g/t or synth_f/g/t, episodes/); default: generate
#   --runs    where runs go (default runs/); outputs in <runs>/<preset>
#   --archive the small outputs (result JSONs, training and pre-training summaries, stage times)
#             are also kept in DIR, and a result found there, made by the same command and
#             config, is taken from it instead of being re-made (nor is its model trained), so
#             a run folder that was lost continues from what was committed (default: the
#             preset's ARCHIVE, docs/results/bench/run for bench; none for tiny and paper)
#   --results only the result files of the chosen tables whose name (as experiments/tables.yaml
#             gives it, e.g. eval/pfnet_f.json) matches one of these shell globs, and what they
#             need: e.g. --only table1 --results 'eval/pfnet*' re-makes PF-net's cells alone
#             (the tables are still written over every result there is)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
preset=bench only="" data="" runs=runs seeds="" eval_only="" archive="" no_archive="" globs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --data) data="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --eval-only) eval_only=1; shift ;;
    --archive) archive="$2"; shift 2 ;;
    --no-archive) no_archive=1; shift ;;
    --results) globs="$2"; shift 2 ;;
    -h|--help) sed -n '2,31p' "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
preset_file="experiments/presets/$preset.sh"
[ -f "$preset_file" ] || { echo "reproduce.sh: unknown preset '$preset' (no $preset_file)" >&2; exit 2; }
if [ -n "$data" ] && [ ! -d "$data" ]; then
  echo "reproduce.sh: data folder '$data' does not exist" >&2
  exit 2
fi
# The preset's variables, as a preset that does not set them has them.
PRETRAIN_SET=() TRAIN_SET=() TRACK_SET=() PFNET_SET=() LASER_SET=() PFNET_S3D_SET=()
LASER_S3D_SET=() SEEDS=1 ARCHIVE=""
# shellcheck source=/dev/null
source "$preset_file"
[ -n "$seeds" ] || seeds="$SEEDS"
[ -n "$archive" ] || archive="$ARCHIVE"
[ -z "$no_archive" ] || archive=""
[ -z "$archive" ] || mkdir -p "$archive"
[[ "$seeds" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce.sh: --seeds '$seeds' (a positive integer)" >&2; exit 2; }
R="$runs/$preset"
# The absolute forms floc plan writes into composed configs (the working folder's physical path).
here_abs="$(pwd -P)"
case "$R" in /*) R_abs="$R" ;; *) R_abs="$here_abs/$R" ;; esac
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
# stages.tsv: each stage's wall seconds and CPU seconds (user + system of its processes; unlike
# the wall time, not counted while the run is stopped; on 2 threads about twice the wall time of
# an undisturbed stage; work beside it still costs CPU, as OpenMP threads spin) and the machine
# it ran on (a run folder or archive can outlive its machine, and the next one may differ: the
# bench's F3Loc_s epochs took 1.9-2.5x longer on the machine of 2026-12-20 than on the one before).
# A file from before a column gets it in its header; its older rows have no value there.
# The machine as the results' provenance names it (floc/core/provenance.cpp).
machine="$("$floc" machine)"
stages_header() {
  if [ ! -f "$1" ]; then
    printf 'stage\tseconds\tcpu_seconds\tmachine\n' > "$1"
  elif [ "$(head -n 1 "$1")" = $'stage\tseconds' ]; then
    sed -i '1s/$/\tcpu_seconds\tmachine/' "$1"
  elif [ "$(head -n 1 "$1")" = $'stage\tseconds\tcpu_seconds' ]; then
    sed -i '1s/$/\tmachine/' "$1"
  fi
}
stages_header "$stages"

mkdir -p "$R/hashes"
# weights_of CFG: the weights under the run folder that a composed config names (encoders,
# trunks, branches), one path a line, in the order the config names them.
weights_of() { grep -o "$R/[^ ,}'\"]*\.pt" "$1" 2>/dev/null || true; }
# stage_hash [--no-deps] CMD...: what makes a stage's output, as a hash: its arguments (not the
# binary's path, not --resume), the hash of its --config as resolved with its --set overrides,
# and the size and time of the weights it reads (--checkpoint, and the encoders, trunks and
# branches its composed config names under the run folder), so that a re-made model re-runs
# what uses it. --no-deps leaves the weights out: the key of a result in the archive, which
# outlives the weights that made it.
stage_hash() {
  local prev="" x cfg="" args=() sets=() deps=() nodeps=""
  [ "$1" = --no-deps ] && { nodeps=1; shift; }
  shift
  for x in "$@"; do
    case "$prev" in --config) cfg="$x" ;; --set) sets+=(--set "$x") ;; --checkpoint) deps+=("$x") ;; esac
    # The weights a room classifier reads, and the classifier a room-prior result reads.
    if [ "$prev" = --set ]; then
      case "$x" in
        encoder.checkpoint=* | encoder.path=*) deps+=("${x#*=}") ;;
        localization.room_prior.classifier=*) deps+=("${x#*=}/classifier.pt") ;;
      esac
    fi
    if [ -n "$nodeps" ]; then x="${x//"$R_abs"\//<run>/}" x="${x//"$R"\//<run>/}" x="${x//"$here_abs"\//<repo>/}"; fi
    [ "$x" = --resume ] || args+=("$x")
    prev="$x"
  done
  if [ -n "$cfg" ] && [ -z "$nodeps" ]; then
    while IFS= read -r x; do deps+=("$x"); done < <(weights_of "$cfg")
  fi
  # A result's key holds no absolute path (floc plan writes them): it is the same wherever the
  # checkout and the run folder are.
  [ -z "$nodeps" ] || { deps=(); sets+=(--relative-to "$R_abs" --relative-to "$here_abs"); }
  {
    printf '%s\n' "${args[@]}"
    if [ -n "$cfg" ]; then "$floc" config-hash --config "$cfg" "${sets[@]}"; fi
    for x in "${deps[@]}"; do stat -c '%n %s %Y' "$x" 2>/dev/null || echo "$x missing"; done
  } | sha256sum | cut -c1-16
}
# stale NAME OUT HASH: the output (and a training stage's run folder) of a stage whose hash
# changed moves aside. A stage made before hashes were recorded adopts the current hash.
stale() {
  local name="$1" out="$2" h="$3" hf="$R/hashes/$1" old=""
  if [ -e "$out" ]; then
    [ -f "$hf" ] || { echo "$h" > "$hf"; return 0; }
    old=$(cat "$hf")
  elif [ -f "$hf.started" ]; then
    old=$(cat "$hf.started")  # an interrupted stage: resume only under the same config
  else
    return 0
  fi
  [ "$old" = "$h" ] && return 0
  case "$name" in
    data|semantics)
      echo "reproduce.sh: the data config changed since $out was made; remove $(dirname "$out") and the runs made from it, or restore the config" >&2
      exit 2 ;;
    train_*|pretrain_*)
      local d t
      d=$(dirname "$out") t=$(date +%Y%m%d-%H%M%S)
      echo "[stale] $name: command or config changed; the old run moves to $d.stale-$t"
      mv "$d" "$d.stale-$t" ;;
    *)
      echo "[stale] $name: command or config changed; re-running"
      rm -f "$out" ;;
  esac
  rm -f "$hf" "$hf.started"
}
# stage_kind NAME: data (the data stages: not archived), run (a training or pre-training: its
# summary is archived, its weights are not, and it is never restored from the archive) or
# result (a result file: archived with its key, and restored from the archive).
stage_kind() {
  case "$1" in
    data | data_hard | semantics | targets) echo data ;;
    train_* | pretrain_* | room_classifier_*) echo run ;;
    *) echo result ;;
  esac
}
# stage NAME OUTPUT CMD...: runs CMD unless OUTPUT exists (made by the same command and config);
# logs to logs/NAME.log and times it.
declare -A seen=()
stage() {
  local name="$1" out="$2" kind
  shift 2
  [ -n "${seen[$name]:-}" ] && [ -e "$out" ] && return 0
  kind=$(stage_kind "$name")
  if [ "$kind" = result ]; then from_archive "$name" "$out" "$@" && return 0; fi
  if [ -n "$eval_only" ] && [ ! -e "$out" ] && [ "$kind" = run ]; then
    [ -n "${seen[$name]:-}" ] || echo "[miss] $name (--eval-only: not trained here)"
    seen[$name]=1
    return 0
  fi
  local h
  h=$(stage_hash "$@")
  stale "$name" "$out" "$h"
  if [ -e "$out" ]; then
    if [ -z "${seen[$name]:-}" ]; then
      echo "[skip] $name (have $out)"
      # made before the archive was in use, or the archive holds an older one: kept there too
      [ -z "$archive" ] || [ -f "$R/hashes/$name.archived" ] || archive_sync "$name" "$out" "$@"
    fi
    seen[$name]=1
    return 0
  fi
  # A run folder moved aside has nothing to resume.
  local cmd=() x
  for x in "$@"; do
    if [ "$x" = --resume ] && [ ! -e "$(dirname "$out")/last.pt" ]; then continue; fi
    cmd+=("$x")
  done
  set -- "${cmd[@]}"
  echo "[run ] $name"
  echo "$h" > "$R/hashes/$name.started"
  local t0 cpu TIMEFORMAT='%3U %3S'
  t0=$(date +%s)
  if ! { time "$@" > "$R/logs/$name.log" 2>&1; } 2> "$R/logs/$name.cpu"; then
    echo "reproduce.sh: stage '$name' failed; last lines of $R/logs/$name.log:" >&2
    tail -n 15 "$R/logs/$name.log" >&2
    exit 1
  fi
  local dt=$(( $(date +%s) - t0 ))
  cpu=$(awk '{ printf "%.0f", $1 + $2 }' "$R/logs/$name.cpu")
  echo "$h" > "$R/hashes/$name.tmp" && mv "$R/hashes/$name.tmp" "$R/hashes/$name"
  rm -f "$R/hashes/$name.started"
  printf '%s\t%s\t%s\t%s\n' "$name" "$dt" "$cpu" "$machine" >> "$stages"
  if [ -n "$archive" ]; then
    stages_header "$archive/stages.tsv"
    printf '%s\t%s\t%s\t%s\n' "$name" "$dt" "$cpu" "$machine" >> "$archive/stages.tsv"
    archive_put "$name" "$out" "$@"
  fi
  echo "       $name: ${dt} s (CPU ${cpu} s)"
}

# The archive (--archive): a run folder of the small outputs only, committed for the bench, so
# that results outlive the run folder and its weights. keys/NAME is each result's stage_hash
# --no-deps when it was made.
# result_key NAME CMD...: a result's key (stage_hash --no-deps), once per invocation, in KEY[NAME].
declare -A KEY=()
result_key() {
  local name="$1"
  shift
  [ -n "${KEY[$name]:-}" ] || KEY[$name]=$(stage_hash --no-deps "$@")
}
# A result's key leaves out the weights it reads (they do not outlive the run folder), so a model
# or pre-training re-made under another config would not make what uses it stale in the
# archive: a fusion row's key does not change when its multi-view branch is re-trained under
# another checkpoint rule. keys/NAME.deps lists, for each run whose weights the result's config
# names (model and pre-training runs under the run folder, and the runs that those read in turn),
# the hash of that run's composed config; a result whose list differs is made again. A result
# archived before these lists were kept has none, and is taken as it is.
# dep_keys CFG: fills DEPKEYS[CFG] with those lines for one composed config, sorted, in this
# shell (it and CFGHASH cache them for the invocation).
declare -A DEPKEYS=() CFGHASH=()
dep_keys() {
  local cfg="$1" p rel kind name dcfg lines=""
  [ -z "${DEPKEYS[$cfg]+x}" ] || return 0
  while IFS= read -r p; do
    rel="${p#"$R"/}"
    case "$rel" in models/*) kind=model ;; pretrain/*) kind=pretrain ;; *) continue ;; esac
    name="${rel#*/}" name="${name%%/*}" dcfg="$R/configs/$kind/$name.yaml"
    [ -f "$dcfg" ] || continue
    [ -n "${CFGHASH[$dcfg]:-}" ] ||
      CFGHASH[$dcfg]=$("$floc" config-hash --config "$dcfg" --relative-to "$R_abs" --relative-to "$here_abs")
    dep_keys "$dcfg"
    lines+="$kind/$name ${CFGHASH[$dcfg]}"$'\n'"${DEPKEYS[$dcfg]}"$'\n'
  done < <(weights_of "$cfg" | sort -u)
  DEPKEYS[$cfg]=$(printf '%s' "$lines" | sed '/^$/d' | sort -u)
}
# result_deps NAME CMD...: the dependencies' lines of a result (dep_keys of its --config; none
# without one), in DEPS[NAME].
declare -A DEPS=()
result_deps() {
  local name="$1" prev="" x
  shift
  [ -z "${DEPS[$name]+x}" ] || return 0
  DEPS[$name]=""
  for x in "$@"; do
    if [ "$prev" = --config ]; then
      dep_keys "$x"
      DEPS[$name]="${DEPKEYS[$x]}"
      return 0
    fi
    prev="$x"
  done
}
# deps_differ NAME CMD...: whether the archive's keys/NAME.deps differs from the result's
# dependencies now (a missing file differs).
deps_differ() {
  local name="$1"
  result_deps "$@"
  [ -f "$archive/keys/$name.deps" ] || return 0
  [ "$(cat "$archive/keys/$name.deps")" != "${DEPS[$name]}" ]
}
# archive_put NAME OUT CMD...: keeps a finished stage's small outputs in the archive: a result
# file, its key and its dependencies' keys (keys/NAME.deps), or a training or pre-training run's
# summary.json and metrics.csv.
archive_put() {
  [ -n "$archive" ] || return 0
  local name="$1" out="$2" rel d f files
  shift 2
  rel="${out#"$R"/}"
  case "$(stage_kind "$name")" in
    data) return 0 ;;
    run)
      d="$(dirname "$rel")" files=(summary.json metrics.csv)
      # The pictures the README shows (a few hundred kB each), of the room style run only.
      [ "$name" != pretrain_room_style ] || files+=(purity.png cleaning.png)
      mkdir -p "$archive/$d"
      for f in "${files[@]}"; do
        if [ -f "$R/$d/$f" ]; then cp "$R/$d/$f" "$archive/$d/$f.tmp" && mv "$archive/$d/$f.tmp" "$archive/$d/$f"; fi
      done ;;
    result)
      result_key "$name" "$@"
      mkdir -p "$archive/$(dirname "$rel")" "$archive/keys"
      cp "$out" "$archive/$rel.tmp" && mv "$archive/$rel.tmp" "$archive/$rel"
      echo "${KEY[$name]}" > "$archive/keys/$name.tmp" && mv "$archive/keys/$name.tmp" "$archive/keys/$name"
      result_deps "$name" "$@"
      if [ -n "${DEPS[$name]}" ]; then printf '%s\n' "${DEPS[$name]}"; fi > "$archive/keys/$name.deps.tmp"
      mv "$archive/keys/$name.deps.tmp" "$archive/keys/$name.deps" ;;
  esac
}
# archive_sync NAME OUT CMD...: a stage's output that the run folder has (and did not take from
# the archive) goes into the archive where the archive lacks it or holds another.
archive_sync() {
  local name="$1" out="$2" rel
  shift 2
  rel="${out#"$R"/}"
  case "$(stage_kind "$name")" in
    data) return 0 ;;
    run) cmp -s "$out" "$archive/$rel" || archive_put "$name" "$out" ;;
    result)
      result_key "$name" "$@"
      if ! cmp -s "$out" "$archive/$rel" || [ "$(cat "$archive/keys/$name" 2>/dev/null)" != "${KEY[$name]}" ] ||
        deps_differ "$name" "$@"; then
        archive_put "$name" "$out" "$@"
      fi ;;
  esac
}
# from_archive NAME OUT CMD...: a result that the run folder lacks and the archive has, made by
# the same command and config (its key), is copied into the run folder (hashes/NAME.archived
# holds its key): the stage and the training it needs are skipped. Returns 1 where the result
# is to be made here (the archive has none under this key, or the run folder made its own); that
# answer holds for the rest of the invocation (archive_no), so stage() does not ask again what
# its caller asked.
declare -A archive_no=()
from_archive() {
  local name="$1" out="$2" rel
  shift 2
  [ -n "$archive" ] || return 1
  [ -z "${archive_no[$name]:-}" ] || return 1
  archive_no[$name]=1  # cleared below where the result is the archive's
  rel="${out#"$R"/}"
  if [ -e "$out" ]; then
    [ -f "$R/hashes/$name.archived" ] || return 1
    result_key "$name" "$@"
    if [ "$(cat "$R/hashes/$name.archived")" = "${KEY[$name]}" ]; then
      unset "archive_no[$name]"
      return 0
    fi
    rm -f "$out" "$R/hashes/$name.archived"  # restored under another command or config
  fi
  [ -f "$archive/$rel" ] || return 1
  result_key "$name" "$@"
  if [ "$(cat "$archive/keys/$name" 2>/dev/null)" != "${KEY[$name]}" ]; then
    [ -n "${seen[$name]:-}" ] || echo "[old ] $name: the archived $rel was made by another command or config; re-making it"
    seen[$name]=1
    return 1
  fi
  if [ -f "$archive/keys/$name.deps" ] && deps_differ "$name" "$@"; then
    [ -n "${seen[$name]:-}" ] || echo "[old ] $name: the archived $rel was made from weights of runs configured otherwise ($archive/keys/$name.deps); re-making it"
    seen[$name]=1
    return 1
  fi
  unset "archive_no[$name]"
  mkdir -p "$(dirname "$out")"
  cp "$archive/$rel" "$out.tmp" && mv "$out.tmp" "$out"
  echo "${KEY[$name]}" > "$R/hashes/$name.archived"
  echo "[arch] $name (from $archive/$rel)"
  seen[$name]=1
  return 0
}

# Data: generated for synthetic presets, or the given folder.
if [ -z "$data" ]; then
  D="$R/data"
  stage data "$D/dataset.yaml" "$floc" synth dataset --config "$DATA_CONFIG" --out "$D"
  # Each floor's top-down class raster (semantics.png, from the layouts) for the Ego2-Map-style
  # pre-training; a data set without layouts (real Gibson) leaves it on map.png's walls.
  stage semantics "$D/classes.yaml" "$floc" synth semantics --data "$D"
  # The captures' per-pixel depth and classes (episodes/depth/, classes/) for the 3DP-as-described
  # (Pri3D-style) pre-training; a real data set brings its own depth images.
  stage targets "$D/episodes/targets.yaml" "$floc" synth targets --data "$D"
else
  D="$data"
fi
prefix=synth
[ -d "$D/gibson_f" ] && prefix=gibson
SF="$D/${prefix}_f" SG="$D/${prefix}_g" ST="$D/${prefix}_t" SS="$D/${prefix}_s3d"
for s in "$SF" "$SG"; do [ -d "$s" ] || { echo "reproduce.sh: $s does not exist" >&2; exit 2; }; done

# The runs (experiments/runs.yaml) composed for this preset: CFG[kind/name] is the config,
# NEEDS[kind/name] the runs that must finish first.
# Seed k > 0 adds the runs <name>@k (floc plan --seed k).
declare -A CFG=() NEEDS=()
for ((k = 0; k < seeds; k++)); do
  while IFS=$'\t' read -r kind name cfg needs; do
    CFG[$kind/$name]="$cfg"
    NEEDS[$kind/$name]="${needs//,/ }"
  done < <("$floc" plan --preset-dir "$PRESET_DIR" --run "$R" --out "$R/configs" --seed "$k" \
             --set-dir "f=$SF" --set-dir "g=$SG" --set-dir "t=$ST" --set-dir "s3d=$SS" \
             --set-dir "episodes=$D/episodes")
done
cfg_of() {  # cfg_of KIND/NAME -> its composed config, or an error naming it
  [ -n "${CFG[$1]:-}" ] || { echo "reproduce.sh: experiments/runs.yaml has no run $1" >&2; exit 2; }
  echo "${CFG[$1]}"
}
needs() {  # needs KIND/NAME: runs what it needs first
  local n
  cfg_of "$1" > /dev/null  # an error naming a run that runs.yaml does not have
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
# resume_flag DIR: --resume where DIR holds an interrupted training (stage drops it when the run
# goes stale).
resume_flag() { [ ! -f "$1/last.pt" ] || echo --resume; }
train() {  # train NAME (after what it needs)
  local cfg
  needs "model/$1"
  cfg=$(cfg_of "model/$1")
  # shellcheck disable=SC2046
  stage "train_$1" "$R/models/$1/summary.json" "$floc" train --config "$cfg" --out "$R/models/$1" \
    "${TRAIN_SET[@]}" $(resume_flag "$R/models/$1")
}
# The room prior of the "+ room prior (true type)" rows: the true room's type as one-hot evidence
# (the upper bound of the prior), eps from the validation sweep (scripts/room_prior_sweep.sh:
# the largest eps of its grid at the best validation R@1 m of the oracle).
ROOM_PRIOR_EPS=0.3
ORACLE_ROOM_PRIOR=(--set room_prior.source=truth --set "room_prior.eps=$ROOM_PRIOR_EPS")
MODEL_ROOM_PRIOR=(--set localization.room_prior.source=truth --set "localization.room_prior.eps=$ROOM_PRIOR_EPS")
# The same models without it (roomprior0_ results): their own evaluation, so that a comparison
# with the prior pairs the same weights even where the plain row's result is an archived one made
# from an earlier training of the same config.
MODEL_ROOM_PRIOR_OFF=(--set localization.room_prior.source=none)
# The room prior fed by an image classifier trained on the map's room labels (room_classifier
# below): roomcls_ (a softmax regression on the model's own trunk) and roomdisc_ (the room
# discriminator: the clusters of the room style encoder of the model's seed). eps and beta from
# the validation sweep of seed 0 (scripts/room_classifier_sweep.sh; the grid's best mean
# validation R@1 m over synth_f and synth_g).
ROOM_CLS=(--set localization.room_prior.source=classifier --set localization.room_prior.eps=0.8 --set localization.room_prior.beta=0.25)
ROOM_DISC=(--set localization.room_prior.source=classifier --set localization.room_prior.eps=0.9 --set localization.room_prior.beta=0.5)
# room_classifier linear|clusters MODEL: the classifier of a roomcls_ (linear: on MODEL's trunk)
# or roomdisc_ (clusters: of the room style encoder of MODEL's seed) result, fitted on the training
# frames of MODEL's set, in $R/room_classifier/KIND_MODEL; CLASSIFIER_FLAG is the flag that gives
# it to floc eval / floc track.
room_classifier() {
  local kind="$1" model="$2" tag="" set="$SF" out cmd
  [[ "$model" != *@* ]] || tag="@${model#*@}"
  [[ "$model" != s3d_* ]] || set="$SS"
  out="$R/room_classifier/${kind}_$model"
  if [ "$kind" = linear ]; then
    cmd=("$floc" room-classifier --config experiments/room_classifier/linear.yaml --dataset "$set" \
      --out "$out" --set "encoder.config=$(cfg_of "model/$model")" --set "encoder.checkpoint=$R/models/$model/best.pt")
  else
    pretrain "room_style$tag"
    cmd=("$floc" room-classifier --config experiments/room_classifier/clusters.yaml --dataset "$set" \
      --out "$out" --set "encoder.path=$R/pretrain/room_style$tag/encoder.pt")
  fi
  stage "room_classifier_${kind}_$model" "$out/summary.json" "${cmd[@]}"
}
classifier_flag() { echo "localization.room_prior.classifier=$R/room_classifier/$1_$2"; }  # classifier_flag KIND MODEL
# Table 2h: tracking on the hard set with noisy odometry (the defaults of floc/eval/oracle.h, as
# experiments/oracle/track_noisy.yaml gives them to the oracle).
MODEL_ODOMETRY_NOISE=(--set localization.odometry.noise=gaussian)
# hard_set: the hard tracking set (HARD_TRACK_CONFIG of the preset), generated on first use.
SH="$R/data_hard/synth_t"
hard_set() {
  [ -n "${HARD_TRACK_CONFIG:-}" ] || { echo "reproduce.sh: preset $preset has no HARD_TRACK_CONFIG (the hard tracking set)" >&2; exit 2; }
  stage data_hard "$R/data_hard/dataset.yaml" "$floc" synth dataset --config "$HARD_TRACK_CONFIG" --out "$R/data_hard"
}
set_dir() { case "$1" in f) echo "$SF" ;; g) echo "$SG" ;; s3d) echo "$SS" ;; esac; }  # set_dir f|g|s3d
# evaluate NAME f|g|s3d [OUT FLAG...]: eval/OUT.json (default NAME_SET), floc eval of run NAME
# with the FLAGs of the result's variant (variant_flags).
evaluate() {
  local name="$1" s="$2" out="${3:-$1_$2}" cfg
  shift 2
  if [ $# -gt 0 ]; then shift; fi
  cfg=$(cfg_of "model/$name")
  local cmd=("$floc" eval --config "$cfg" --checkpoint "$R/models/$name/best.pt" \
    --split test --dataset "$(set_dir "$s")" --out "$R/eval/$out.json" "$@")
  from_archive "eval_$out" "$R/eval/$out.json" "${cmd[@]}" && return 0
  train "$name"
  [ -e "$R/models/$name/summary.json" ] || return 0  # --eval-only and not trained (or its training not finished)
  # NEED_CLASSIFIER="KIND MODEL": the room classifier the result reads, made first.
  if [ -n "${NEED_CLASSIFIER:-}" ]; then
    # shellcheck disable=SC2086
    room_classifier $NEED_CLASSIFIER
    [ -e "$R/room_classifier/${NEED_CLASSIFIER/ /_}/summary.json" ] || return 0  # --eval-only
  fi
  stage "eval_$out" "$R/eval/$out.json" "${cmd[@]}"
}
track() {  # track NAME t|hard OUT [FLAG...]: eval/OUT.json, floc track of run NAME on synth_t
  # or the hard set ($SH; the FLAGs then give the noisy odometry)
  local name="$1" out="$3" cfg dir="$ST"
  [ "$2" = hard ] && dir="$SH"
  shift 3
  cfg=$(cfg_of "model/$name")
  local cmd=("$floc" track --config "$cfg" --checkpoint "$R/models/$name/best.pt" \
    --split test --dataset "$dir" --out "$R/eval/$out.json" --figure "$R/figures/$out.png" "${TRACK_SET[@]}" "$@")
  from_archive "$out" "$R/eval/$out.json" "${cmd[@]}" && return 0
  train "$name"
  [ -e "$R/models/$name/summary.json" ] || return 0  # --eval-only and not trained (or its training not finished)
  [ "$dir" = "$ST" ] || hard_set  # the hard set is made only where a result must be
  if [ -n "${NEED_CLASSIFIER:-}" ]; then
    # shellcheck disable=SC2086
    room_classifier $NEED_CLASSIFIER
    [ -e "$R/room_classifier/${NEED_CLASSIFIER/ /_}/summary.json" ] || return 0  # --eval-only
  fi
  stage "$out" "$R/eval/$out.json" "${cmd[@]}"
}
oracle() {  # oracle NAME SET_DIR CONFIG [flags]: ground-truth-depth localization
  local name="$1" dir="$2" cfg="$3"
  shift 3
  stage "$name" "$R/eval/$name.json" "$floc" eval-oracle --config "$cfg" --dataset "$dir" \
    --split test --out "$R/eval/$name.json" "$@"
}

oracle_config() { if [ "$1" = s3d ]; then echo experiments/oracle/s3d.yaml; else echo experiments/oracle/default.yaml; fi; }

# The ground-truth-depth oracle at the column count a model outputs (what its rays can reach):
# oracle_cols MODEL SET OUT [FLAG...], after MODEL's evaluation on that set: eval/OUT.json, the
# FLAGs (of the result's variant) given to eval-oracle.
oracle_cols() {
  local json="$R/eval/$1_$2.json" cols model="$1" s="$2" out="$3"
  shift 3
  NEED_CLASSIFIER="" evaluate "$model" "$s"
  [ -f "$json" ] || return 0  # --eval-only and not trained (or not archived)
  cols=$(sed -n 's/^ *"columns": *\([0-9]*\).*/\1/p' "$json")
  [ -n "$cols" ] || { echo "reproduce.sh: $json has no 'columns'" >&2; exit 1; }
  oracle "$out" "$(set_dir "$s")" "$(oracle_config "$s")" --depth-source map --set "depth_columns=$cols" "$@"
}

# The no-image baseline at MODEL's column count: the per-column mean depth of the training
# split for every frame (constant MODEL SET).
constant() {
  local cfg out="constant_$1_$2"
  cfg=$(cfg_of "model/$1")
  stage "$out" "$R/eval/$out.json" "$floc" eval --config "$cfg" --constant-depth \
    --split test --dataset "$(set_dir "$2")" --out "$R/eval/$out.json"
}

# PF-net (re-implemented, floc/baselines/pfnet): one run per training set, f (synth_f chunks,
# Table 1) and s3d (Structured3D frames as one-view segments, Table 3), from
# experiments/baselines/pfnet.yaml under the preset's pfnet.yaml; PFNET_SET from the preset.
# baseline_config NAME: experiments/baselines/NAME.yaml under the preset's NAME.yaml, composed
# into the run folder; prints its path.
baseline_config() {
  local cfg="$R/configs/baseline/$1.yaml"
  mkdir -p "$R/configs/baseline"
  printf '# %s, composed by reproduce.sh: the bases in order.\nbase: [%s, %s]\n' "$1" \
    "$here/experiments/baselines/$1.yaml" "$here/$PRESET_DIR/$1.yaml" > "$cfg"
  echo "$cfg"
}
# pfnet_set SET: the per-set settings of its training and evaluation commands (so that a change
# re-makes both): map resolution, and for s3d the preset's PFNET_S3D_SET.
pfnet_set() {
  if [ "$1" = s3d ]; then
    echo --set dataset.resolution_m_per_px=0.02 "${PFNET_S3D_SET[@]}"
  else
    echo --set dataset.resolution_m_per_px=0.01
  fi
}
# seed_set TAG: the --set of a baseline run's training seed ("" for seed 0, whose commands stay
# as they were; "@k": train.seed k).
seed_set() { [ -z "$1" ] || echo --set "train.seed=${1#@}"; }
# baseline_train pfnet|laser f|s3d [@k]: a learned localizer's training on one set, with its
# per-set settings (pfnet_set / laser_set) and the preset's PFNET_SET / LASER_SET.
baseline_train() {
  local name="$1" t="$2" tag="${3:-}" cfg d
  local -n preset_set="${name^^}_SET"
  cfg=$(baseline_config "$name")
  d="$R/models/${name}_$t$tag"
  # shellcheck disable=SC2046
  stage "train_${name}_$t$tag" "$d/summary.json" "$floc" "$name-train" --config "$cfg" \
    --out "$d" --set "dataset.path=$(set_dir "$t")" $("${name}_set" "$t") "${preset_set[@]}" \
    $(seed_set "$tag") $(resume_flag "$d")
}
# baseline_eval pfnet|laser f|g|s3d [@k]: eval/NAME[@k]_SET.json (the f run for f and g)
baseline_eval() {
  local name="$1" s="$2" t=f cfg tag="${3:-}" out
  local -n preset_set="${name^^}_SET"
  [ "$s" = s3d ] && t=s3d
  cfg=$(baseline_config "$name")
  out="$R/eval/$name${tag}_$s.json"
  # shellcheck disable=SC2046,SC2207
  local cmd=("$floc" "$name-eval" --config "$cfg" \
    --checkpoint "$R/models/${name}_$t$tag/best.pt" --set "dataset.path=$(set_dir "$s")" \
    $("${name}_set" "$s") --split test --out "$out" "${preset_set[@]}")
  from_archive "eval_$name${tag}_$s" "$out" "${cmd[@]}" && return 0
  baseline_train "$name" "$t" "$tag"
  [ -e "$R/models/${name}_$t$tag/summary.json" ] || return 0  # --eval-only and not trained (or its training not finished)
  stage "eval_$name${tag}_$s" "$out" "${cmd[@]}"
}

# LASER (re-implemented, floc/baselines/laser): one run per camera, f (synth_f's single views,
# for Tables 1 and 2: synth_g and synth_t share its camera) and s3d (synth_s3d, Table 3), from
# experiments/baselines/laser.yaml under the preset's laser.yaml; LASER_SET from the preset.
laser_set() {  # the per-set settings: map resolution and image height (s3d: and LASER_S3D_SET)
  if [ "$1" = s3d ]; then
    echo --set dataset.resolution_m_per_px=0.02 --set images.height=90 "${LASER_S3D_SET[@]}"
  else
    echo --set dataset.resolution_m_per_px=0.01
  fi
}
# laser_track @k|"" t|hard: eval/track_laser[@k].json, the f run's scores in the histogram filter
# on synth_t (hard: eval/track_hard_laser[@k].json on $SH, noisy odometry)
laser_track() {
  local cfg tag="$1" out dir="$ST" extra=()
  out="track_laser$tag"
  if [ "$2" = hard ]; then
    out="track_hard_laser$tag" dir="$SH" extra=("${MODEL_ODOMETRY_NOISE[@]}")
  fi
  cfg=$(baseline_config laser)
  local cmd=("$floc" laser-track --config "$cfg" \
    --checkpoint "$R/models/laser_f$tag/best.pt" --set "dataset.path=$SF" --dataset "$dir" \
    --split test --out "$R/eval/$out.json" "${TRACK_SET[@]}" "${LASER_SET[@]}" "${extra[@]}")
  from_archive "$out" "$R/eval/$out.json" "${cmd[@]}" && return 0
  baseline_train laser f "$tag"
  [ -e "$R/models/laser_f$tag/summary.json" ] || return 0  # --eval-only and not trained (or its training not finished)
  [ "$dir" = "$ST" ] || hard_set
  stage "$out" "$R/eval/$out.json" "${cmd[@]}"
}

# variant_flags VARIANT RUN: the flags a result's variant gives floc eval / floc track of RUN
# (VARIANT_FLAGS) and the room classifier it reads (NEED_CLASSIFIER, "KIND RUN", made first).
variant_flags() {
  VARIANT_FLAGS=() NEED_CLASSIFIER=""
  case "$1" in
    -) ;;
    mcl) VARIANT_FLAGS=(--set localization.method=mcl) ;;  # MCL on the rays of each view
    posefree) VARIANT_FLAGS=(--sources-at-reference) ;;    # the multi-view diagnostic
    roomprior) VARIANT_FLAGS=("${MODEL_ROOM_PRIOR[@]}") ;;
    roomprior0) VARIANT_FLAGS=("${MODEL_ROOM_PRIOR_OFF[@]}") ;;
    roomcls) VARIANT_FLAGS=("${ROOM_CLS[@]}" --set "$(classifier_flag linear "$2")") NEED_CLASSIFIER="linear $2" ;;
    roomdisc) VARIANT_FLAGS=("${ROOM_DISC[@]}" --set "$(classifier_flag clusters "$2")") NEED_CLASSIFIER="clusters $2" ;;
    *) echo "reproduce.sh: variant '$1' of a run's result has no flags here" >&2; exit 2 ;;
  esac
}
# oracle_flags VARIANT: the flags of an oracle result's variant (ORACLE_FLAGS).
oracle_flags() {
  ORACLE_FLAGS=()
  case "$1" in
    -) ;;
    roomprior) ORACLE_FLAGS=("${ORACLE_ROOM_PRIOR[@]}") ;;
    *) echo "reproduce.sh: variant '$1' of an oracle result has no flags here" >&2; exit 2 ;;
  esac
}

# produce FILE KIND SUBJECT SET VARIANT TAG: the stage that writes a result file a table row
# reads, from its line of `floc plan --results` (floc/plan/result_stage.h: the stage's kind, the
# run or method, the set, the variant, a baseline's seed tag; "-" where empty). A stage's name is
# the file's (eval_ before a floc eval's), as the archive's keys know it.
produce() {
  local file="$1" kind="$2" subject="$3" set="$4" variant="$5" tag="$6" b
  b="${file#eval/}" b="${b%.json}"
  [ "$tag" != - ] || tag=""
  NEED_CLASSIFIER=""
  case "$kind" in
    eval) variant_flags "$variant" "$subject"; evaluate "$subject" "$set" "$b" "${VARIANT_FLAGS[@]}" ;;
    track)
      variant_flags "$variant" "$subject"
      [ "$set" != hard ] || VARIANT_FLAGS+=("${MODEL_ODOMETRY_NOISE[@]}")
      track "$subject" "$set" "$b" "${VARIANT_FLAGS[@]}" ;;
    constant) constant "$subject" "$set" ;;
    oracle)
      oracle_flags "$variant"
      oracle "$b" "$(set_dir "$set")" "$(oracle_config "$set")" --method "$subject" "${ORACLE_FLAGS[@]}" ;;
    oracle_cols) oracle_flags "$variant"; oracle_cols "$subject" "$set" "$b" "${ORACLE_FLAGS[@]}" ;;
    track_oracle)
      # noisy odometry on the hard set (exact: the diagnostic with exact odometry)
      local tcfg=experiments/oracle/default.yaml dir="$ST"
      if [ "$set" = hard ]; then
        dir="$SH"
        [ "$variant" = exact ] || tcfg=experiments/oracle/track_noisy.yaml
      fi
      [ "$variant" = exact ] && variant=-
      oracle_flags "$variant"
      local tcmd=("$floc" track-oracle --config "$tcfg" --dataset "$dir" --split test \
        --out "$R/$file" "${TRACK_SET[@]}" "${ORACLE_FLAGS[@]}")
      if [ "$set" = hard ]; then
        from_archive "$b" "$R/$file" "${tcmd[@]}" || { hard_set; stage "$b" "$R/$file" "${tcmd[@]}"; }
      else
        stage "$b" "$R/$file" "${tcmd[@]}"
      fi ;;
    baseline) baseline_eval "$subject" "$set" "$tag" ;;
    baseline_track) laser_track "$tag" "$set" ;;
    *) echo "reproduce.sh: floc plan --results gave an unknown stage kind '$kind' for $file" >&2; exit 2 ;;
  esac
}

# wanted RESULT: whether --results (if given) selects it.
wanted() {
  local g gs
  [ -n "$globs" ] || return 0
  IFS=, read -ra gs <<< "$globs"  # not word-split unquoted: a glob must not expand to files here
  for g in "${gs[@]}"; do
    # shellcheck disable=SC2053
    [[ "$1" == $g ]] && return 0
  done
  return 1
}
# Every table's result files, each produced once; a table whose data set is absent is skipped
# (its rows then say so).
declare -A produced=()
n_wanted=0
for t in ${only//,/ }; do
  # Each result file with its stage (floc plan --results: a name that the grammar or the manifest
  # does not know stops here, before anything runs).
  mapfile -t lines < <("$floc" plan --preset-dir "$PRESET_DIR" --run "$R" --out "$R/configs" \
    --set-dir "f=$SF" --set-dir "g=$SG" --set-dir "t=$ST" --set-dir "s3d=$SS" \
    --set-dir "episodes=$D/episodes" --results "$t" --seeds "$seeds"; echo "rc=$?")
  [ "${lines[-1]}" = rc=0 ] || { echo "reproduce.sh: floc plan --results $t failed (see above)" >&2; exit 2; }
  unset 'lines[-1]'
  results=""
  for line in "${lines[@]}"; do results+="${line%%$'\t'*} "; done
  case "$t" in
    table2) [ -d "$ST" ] || { echo "reproduce.sh: $ST does not exist (tracking set)" >&2; exit 2; } ;;
    table3) [ -d "$SS" ] || { echo "[note] $SS does not exist: Table 3 rows say 'not run'"; continue; } ;;
    table2h) [ -n "${HARD_TRACK_CONFIG:-}" ] || { echo "[note] preset $preset has no hard tracking set: Table 2h rows say 'not run'"; continue; } ;;
  esac
  for line in "${lines[@]}"; do
    IFS=$'\t' read -ra fields <<< "$line"
    r="${fields[0]}"
    [ -n "${produced[$r]:-}" ] && continue
    wanted "$r" || continue
    n_wanted=$((n_wanted + 1))
    produce "${fields[@]}"
    produced[$r]=1
  done
  if [ "$t" = table2 ] || [ "$t" = table2h ]; then
    # Figure 3 (recall vs threshold per history length, every seed of a row: bands over floors
    # and seeds) over the table's tracks, with its CSV, and Figures 1 / 5 (F3Loc beside Ours).
    history=()
    for r in $results; do  # what exists (--eval-only)
      [ ! -f "$R/$r" ] || history+=(--track "$R/$r")
    done
    fig=figure3_history.png
    [ "$t" = table2 ] || fig=figure3_history_hard.png
    [ ${#history[@]} -eq 0 ] || "$floc" figure-history "${history[@]}" --out "$R/figures/$fig"
  fi
  if [ "$t" = table2 ]; then
    if [ -f "$R/figures/track_f3loc_s.png" ] && [ -f "$R/figures/track_ours_s.png" ]; then
      "$floc" figure-compare --image "$R/figures/track_f3loc_s.png" --label "F3Loc_s" \
        --image "$R/figures/track_ours_s.png" --label "Ours_s" --out "$R/figures/figure5_maps.png"
    fi
  fi
done

if [ -n "$globs" ] && [ "$n_wanted" -eq 0 ]; then
  echo "reproduce.sh: --results '$globs' matches no result file of --only '$only' (see floc tables --results TABLE)" >&2
  exit 2
fi
strict=()
# (a --results run leaves other rows as they are: they may have no result)
if [ "$preset" = tiny ] && [ -z "$globs" ]; then strict=(--strict); fi
"$floc" tables --run "$R" --seeds "$seeds" "${strict[@]}"
for p in "$R"/pretrain/*/purity.png; do [ -f "$p" ] && cp "$p" "$R/figures/purity_$(basename "$(dirname "$p")").png"; done
# training_curves DIR: the training curves of every finished training in DIR/models (seeds
# overlaid; a run moved aside as stale and one still training are left out), the picture behind
# each summary's `converged`.
training_curves() {
  local m curves=()
  for m in "$1"/models/*/; do
    [[ "$m" != *.stale-* ]] && [ -f "$m/summary.json" ] && [ -f "$m/metrics.csv" ] && curves+=(--run "${m%/}")
  done
  # A picture, not a result: a log it cannot read is said, and the tables are still written.
  [ ${#curves[@]} -eq 0 ] || "$floc" figure-curves "${curves[@]}" --out "$1/figures/training_curves.png" \
    || echo "[warn] $1/figures/training_curves.png not written (figure-curves failed, see above)" >&2
}
training_curves "$R"
if [ -n "$archive" ]; then
  # The archive's own tables: every result it holds, from this and earlier run folders, over
  # the preset's seeds (or more, if asked): an invocation for fewer seeds (e.g. --seeds 1 for one
  # row) does not hide the other seeds' results, and a row short of seeds says "k of N seeds".
  mkdir -p "$archive/figures"
  for f in figure3_history.png figure3_history.csv figure3_history_hard.png figure3_history_hard.csv \
    figure5_maps.png purity_room_style.png; do
    [ -f "$R/figures/$f" ] && cp "$R/figures/$f" "$archive/figures/$f"
  done
  training_curves "$archive"
  "$floc" tables --run "$archive" --seeds "$(( seeds > SEEDS ? seeds : SEEDS ))"
  echo "archive: $archive (tables/ over every result it holds; commit it to keep them)"
fi
echo
echo "wall and CPU time per stage (s), this and earlier invocations: $stages"
column -t -s $'\t' "$stages" 2>/dev/null || cat "$stages"
echo "tables: $R/tables/{${tables// /,}}.md (.csv); figures: $R/figures/"
echo "reproduce.sh --preset $preset finished in $(( $(date +%s) - start )) s"
