#!/usr/bin/env python3
"""Summary of scripts/mv_diagnosis.sh: recall and depth error of each model, the per-column error
of the multi-view nets against the single-frame net, and what the fusion's selector chose
against which branch was right. Reads OUT_DIR/eval_*.json, posefree_*.json, columns_*.csv and
geometry.txt; prints markdown. Standard library only."""
import csv
import json
import math
import pathlib
import sys
from collections import defaultdict

ROWS = [("s", "F3Loc_s (stride 8)"), ("m_s8", "F3Loc_m, stride 8"), ("m_s4", "F3Loc_m, stride 4"),
        ("f_s8", "F3Loc_f over s + m stride 8"), ("f_s4", "F3Loc_f over s + m stride 4")]


def fail(msg):
    print(f"mv_diagnosis.py: {msg}", file=sys.stderr)
    sys.exit(1)


def load_json(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def load_columns(path):
    """{frame: {"cols": [(pred, gt, w_mv, mv, mono)], "err": m}} of one dump."""
    frames = {}
    try:
        with path.open() as f:
            for i, r in enumerate(csv.DictReader(f)):
                try:
                    fr = frames.setdefault(int(r["frame"]), {"cols": [], "err": float(r["error_m"])})
                    fr["cols"].append((float(r["pred_m"]), float(r["gt_m"]),
                                       float(r["w_mv"]) if "w_mv" in r else None,
                                       float(r["mv_m"]) if "mv_m" in r else None,
                                       float(r["mono_m"]) if "mono_m" in r else None))
                except (KeyError, ValueError) as e:
                    fail(f"{path}:{i + 2}: {e}")
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return frames


def frame_l1(fr, k=0):
    return sum(abs(c[k] - c[1]) for c in fr["cols"]) / len(fr["cols"])


def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else float("nan")


def main():
    if len(sys.argv) != 2:
        fail("usage: mv_diagnosis.py OUT_DIR")
    out = pathlib.Path(sys.argv[1])
    print("| model | columns | R@1m synth_f | R@1m synth_g | L1 synth_f, m | L1 synth_g, m | "
          "R@1m synth_f, sources at the reference |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for key, label in ROWS:
        ev = {s: out / f"eval_{key}_{s}.json" for s in "fg"}
        if not all(p.is_file() for p in ev.values()):
            print(f"| {label} | not run | | | | | |")
            continue
        j = {s: load_json(p) for s, p in ev.items()}
        pf = out / f"posefree_{key}_f.json"
        pf_cell = f"{100 * load_json(pf)['recall_1m']:.1f}" if pf.is_file() else "-"
        conv = "" if j["f"].get("converged", True) else " (not converged)"
        print(f"| {label}{conv} | {j['f']['columns']} | {100 * j['f']['recall_1m']:.1f} | "
              f"{100 * j['g']['recall_1m']:.1f} | {j['f']['l1_m']:.3f} | {j['g']['l1_m']:.3f} | "
              f"{pf_cell} |")
    n = load_json(out / "eval_s_f.json")["n"] if (out / "eval_s_f.json").is_file() else "?"
    print(f"\n{n} test frames per set, one seed.\n")

    # Per-column error by position in the image (fifths of the width), s against m.
    for s in "fg":
        dumps = {k: out / f"columns_{k}_{s}.csv" for k in ("s", "m_s8", "m_s4")}
        if not all(p.is_file() for p in dumps.values()):
            continue
        data = {k: load_columns(p) for k, p in dumps.items()}
        print(f"Per-column L1 (m) on synth_{s} by position in the image (left to right fifths):\n")
        print("| model | " + " | ".join(f"{i + 1}/5" for i in range(5)) +
              " | columns within 10 % | frames where m < s |")
        print("|---|" + "---:|" * 7)
        s_frames = data["s"]
        for k, fr in data.items():
            bins = defaultdict(list)
            within = mean(abs(c[0] - c[1]) <= 0.1 * c[1] for f in fr.values() for c in f["cols"])
            for f in fr.values():
                n_c = len(f["cols"])
                for c, col in enumerate(f["cols"]):
                    bins[min(4, c * 5 // n_c)].append(abs(col[0] - col[1]))
            better = "-" if k == "s" else (
                f"{mean(frame_l1(f) < frame_l1(s_frames[i]) for i, f in fr.items()):.2f}")
            print(f"| {k} | " + " | ".join(f"{mean(bins[b]):.3f}" for b in range(5)) +
                  f" | {within:.2f} | {better} |")
        print()

    # The selector against which branch was right (per frame, by L1 over the columns).
    for key in ("f_s8", "f_s4"):
        for s in "fg":
            p = out / f"columns_{key}_{s}.csv"
            if not p.is_file():
                continue
            fr = load_columns(p)
            w = [f["cols"][0][2] for f in fr.values()]
            mv_l1 = [frame_l1(f, 3) for f in fr.values()]
            mono_l1 = [frame_l1(f, 4) for f in fr.values()]
            fused = [frame_l1(f, 0) for f in fr.values()]
            mv_right = [a < b for a, b in zip(mv_l1, mono_l1)]
            agree = mean((wi > 0.5) == r for wi, r in zip(w, mv_right))
            best = mean(min(a, b) for a, b in zip(mv_l1, mono_l1))
            print(f"{key} on synth_{s}: mean w_mv {mean(w):.2f} (w_mv > 0.5 in "
                  f"{mean(wi > 0.5 for wi in w):.2f} of frames); the mv branch has the lower L1 "
                  f"in {mean(mv_right):.2f}; the selector favours the better branch in "
                  f"{agree:.2f}; L1 fused {mean(fused):.3f} m, mono {mean(mono_l1):.3f}, "
                  f"mv {mean(mv_l1):.3f}, per-frame best branch {best:.3f}")
    geo = out / "geometry.txt"
    if geo.is_file():
        print("\nGeometry of the chunks (scripts/mv_geometry.py):\n")
        print(geo.read_text())


if __name__ == "__main__":
    main()
