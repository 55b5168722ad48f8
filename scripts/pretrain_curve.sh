#!/usr/bin/env bash
# How long a pre-training must run, and at which image size, for what it learns to reach the
# localizer: one pre-training of a method run long with encoder snapshots (train.snapshot_epochs),
# a quick frozen-trunk probe at trunk depth 4 (the runs.yaml row probe_<method>_deep, cut to 4
# epochs) on each snapshot, scored on synth_f's test split, beside the pre-training's own
# per-epoch purity and NMI (its clusters against the true rooms). Writes <out>/<tag>.csv (epochs
# trained, steps, purity, nmi, probe R@1 m and R@0.5 m on synth_f, n) and <tag>.png (purity, NMI
# and probe R@1 m against the steps). Every stage whose output exists is skipped, so a stopped
# run continues.
#
# Usage: scripts/pretrain_curve.sh --method room_style|room_type|pri3d|... [--seed K]
#          [--size 160x120] [--epochs 40] [--snapshots 5,10,20,40] [--run runs/bench]
#          [--out docs/results/bench/pretrain_curve]
#   --run  a bench run folder that scripts/reproduce.sh --preset bench has made data in
#          (<run>/data); the curve's runs go to <run>/pretrain_curve/<tag>/
#   FLOC_BIN: the floc binary (default build/floc/cli/floc)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
floc="${FLOC_BIN:-$here/build/floc/cli/floc}"
method="" seed=0 size=160x120 epochs=40 snapshots=5,10,20,40 run=runs/bench
out=docs/results/bench/pretrain_curve
while [ $# -gt 0 ]; do
  case "$1" in
    --method) method="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --epochs) epochs="$2"; shift 2 ;;
    --snapshots) snapshots="$2"; shift 2 ;;
    --run) run="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "pretrain_curve.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
die() { echo "pretrain_curve.sh: $*" >&2; exit 2; }
[ -n "$method" ] || die "--method is required (a pre-training of experiments/runs.yaml)"
[[ "$size" =~ ^([0-9]+)x([0-9]+)$ ]] || die "--size '$size' is not WxH"
width="${BASH_REMATCH[1]}" height="${BASH_REMATCH[2]}"
[[ "$seed" =~ ^[0-9]+$ ]] || die "--seed '$seed' is not a number"
[[ "$epochs" =~ ^[0-9]+$ ]] || die "--epochs '$epochs' is not a number"
[[ "$snapshots" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--snapshots '$snapshots' is not a comma-separated list of epochs"
[ -x "$floc" ] || die "no floc binary at $floc (scripts/setup.sh builds it, or set FLOC_BIN)"
D="$run/data"
for d in synth_f synth_g synth_t synth_s3d episodes; do
  [ -d "$D/$d" ] || die "$D/$d does not exist (scripts/reproduce.sh --preset bench makes the data)"
done
tag="${method}_${width}x${height}_e${epochs}"
[ "$seed" = 0 ] || tag="$tag@$seed"
W="$run/pretrain_curve/$tag"
mkdir -p "$W" "$out"

# The planned configs of this seed (the pre-training and its depth-4 probe row).
"$floc" plan --preset-dir experiments/presets/cpu --run "$run" --out "$W/configs" --seed "$seed" \
  --set-dir "f=$D/synth_f" --set-dir "g=$D/synth_g" --set-dir "t=$D/synth_t" \
  --set-dir "s3d=$D/synth_s3d" --set-dir "episodes=$D/episodes" > /dev/null
at() { [ "$seed" = 0 ] && echo "$1" || echo "$1@$seed"; }
pre_cfg="$W/configs/pretrain/$(at "$method").yaml"
probe_cfg="$W/configs/model/$(at "probe_${method}_deep").yaml"
[ -f "$pre_cfg" ] || die "experiments/runs.yaml has no pre-training '$method'"
[ -f "$probe_cfg" ] || die "experiments/runs.yaml has no probe row 'probe_${method}_deep'"

# The pre-training, with its snapshots (the last epoch's encoder is encoder.pt).
if [ ! -f "$W/pretrain/summary.json" ]; then
  echo "[run ] pretrain $tag"
  "$floc" pretrain --config "$pre_cfg" --out "$W/pretrain" --set "images.width=$width" \
    --set "images.height=$height" --set "train.epochs=$epochs" \
    --set "train.snapshot_epochs=[$snapshots]" > "$W/pretrain.log" 2>&1 ||
    die "the pre-training failed (see $W/pretrain.log)"
fi
# The probe on each snapshot: the row's network and frozen trunk on a 4-epoch budget (the learning
# rate dropped after the third epoch), not the row's longer one: the curve compares snapshots of
# one pre-training with one another, for which a short probe suffices.
QUICK_PROBE=(--set train.epochs=4 --set train.min_epochs=4 --set optim.lr_step_epochs=3)
IFS=, read -r -a snaps <<< "$snapshots"
for e in "${snaps[@]}"; do
  enc="$W/pretrain/encoder_e$e.pt"
  [ -f "$enc" ] || die "$enc does not exist (is $e in the pre-training's snapshot_epochs?)"
  p="$W/probe_e$e"
  if [ ! -f "$p/summary.json" ]; then
    echo "[run ] probe at epoch $e"
    "$floc" train --config "$probe_cfg" --out "$p" --set "model.trunk_init=$enc" \
      "${QUICK_PROBE[@]}" \
      > "$W/probe_e$e.log" 2>&1 || die "the probe at epoch $e failed (see $W/probe_e$e.log)"
  fi
  if [ ! -f "$p/eval_f.json" ]; then
    "$floc" eval --config "$probe_cfg" --checkpoint "$p/best.pt" --split test \
      --dataset "$D/synth_f" --out "$p/eval_f.json" >> "$W/probe_e$e.log" 2>&1 ||
      die "the probe's evaluation at epoch $e failed (see $W/probe_e$e.log)"
  fi
done

# The table and the figure.
python3 - "$W" "$out/$tag.csv" "$out/${tag}_bands.csv" "$snapshots" <<'EOF'
import csv, json, os, re, sys
w, out_csv, bands_csv, snaps = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(",")
cfg = open(os.path.join(w, "pretrain", "config.yaml")).read()
rows = list(csv.DictReader(open(os.path.join(w, "pretrain", "metrics.csv"))))
# The steps of an epoch: the config's train.steps_per_epoch (every CPU-preset pre-training sets it).
m = re.search(r"steps_per_epoch: (\d+)", cfg)
if not m or int(m.group(1)) == 0:
    sys.exit("pretrain_curve.sh: the pre-training config sets no train.steps_per_epoch")
steps = int(m.group(1))
probe = {}
for e in snaps:
    r = json.load(open(os.path.join(w, f"probe_e{e}", "eval_f.json")))
    probe[int(e)] = r
# metrics.csv's row of epoch e holds the clustering made before that epoch trained (after e - 1
# epochs); summary.json the one after the last epoch. Keyed by the epochs trained.
summary = json.load(open(os.path.join(w, "pretrain", "summary.json")))
clusters = {int(r["epoch"]) - 1: (float(r["purity"]), float(r["nmi"])) for r in rows}
clusters[int(summary["epochs"])] = (summary["final_purity"], summary["final_nmi"])
tmp = out_csv + ".tmp"
with open(tmp, "w", newline="") as f:
    o = csv.writer(f)
    o.writerow(["epochs", "steps", "purity", "nmi", "probe_recall_1m_f", "probe_recall_0.5m_f", "n"])
    for e, (pur, nmi) in sorted(clusters.items()):
        p = probe.get(e)
        o.writerow([e, e * steps, pur, nmi,
                    "" if p is None else p["recall_1m"], "" if p is None else p["recall_0.5m"],
                    "" if p is None else p["n"]])
os.replace(tmp, out_csv)
tmp = bands_csv + ".tmp"
with open(tmp, "w", newline="") as f:
    o = csv.writer(f)
    o.writerow(["x", "series", "mean", "low", "high"])
    for e, (pur, nmi) in sorted(clusters.items()):
        # Every fifth epoch (and the snapshots): a readable axis on a long run.
        if e % 5 and e not in probe:
            continue
        for name, v in (("purity", pur), ("nmi", nmi)):
            o.writerow([e * steps, name + " (clusters vs rooms)", v, v, v])
    for e, p in sorted(probe.items()):
        v = p["recall_1m"]
        o.writerow([e * steps, "probe R@1 m synth_f (frozen trunk to layer4)", v, v, v])
os.replace(tmp, bands_csv)
EOF
"$floc" figure-bands --csv "$out/${tag}_bands.csv" --out "$out/$tag.png" \
  --title "$method pre-training at $size, seed $seed" --x-label "pre-training steps" \
  --y-label "%" > /dev/null
echo "pretrain_curve.sh: $out/$tag.csv, $out/$tag.png"
