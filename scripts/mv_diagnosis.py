#!/usr/bin/env python3
"""Summary of scripts/mv_diagnosis.sh: recall and depth error of each model, the per-column error
of the multi-view nets against the single-frame net, what the fusion's selector chose against
which branch was right, and the chunks' geometry (scripts/mv_geometry.py --json).

  mv_diagnosis.py OUT_DIR [--page FILE.md] [--readme README.md]

prints markdown; --page writes it to a file as well; --readme replaces the block between
<!-- mv:begin --> and <!-- mv:end --> with a short table and the sentences that follow from the
figures (at most 12 lines). Standard library only."""
import argparse
import csv
import json
import pathlib
import random
import sys
from collections import defaultdict

ROWS = [("s", "F3Loc_s (stride 8)"), ("m_s8", "F3Loc_m, stride 8 (the bench's)"),
        ("m_s8_half", "F3Loc_m, stride 8, half the training floors (each twice)"),
        ("m_s8_more", "F3Loc_m, stride 8, four times the training chunks"),
        ("s_more", "F3Loc_s, four times the training chunks"),
        ("f_more", "F3Loc_f over s_more + m_s8_more (four times the chunks)"),
        ("m_s4", "F3Loc_m, stride 4 (trunk to layer1)"),
        ("m_s4d", "F3Loc_m, stride 4 (trunk to layer2, layer2 dilated)"),
        ("f_s8", "F3Loc_f over s + m stride 8"), ("f_s4", "F3Loc_f over s + m stride 4 (layer1)"),
        ("f_s4d", "F3Loc_f over s + m stride 4 (layer2 dilated)"),
        ("f_s8_g", "F3Loc_f over s + m stride 8, selector trained on synth_g")]


def fail(msg):
    print(f"mv_diagnosis.py: {msg}", file=sys.stderr)
    sys.exit(1)


def load_json(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def load_columns(path):
    """{frame: {"cols": [(pred, gt, w_mv, mv, mono)], "id": (scene, chunk)}} of one dump."""
    frames = {}
    try:
        with path.open() as f:
            for i, r in enumerate(csv.DictReader(f)):
                try:
                    fr = frames.setdefault(int(r["frame"]), {
                        "cols": [], "id": (r["scene"], r["chunk"])})
                    fr["cols"].append((float(r["pred_m"]), float(r["gt_m"]),
                                       float(r["w_mv"]) if "w_mv" in r else None,
                                       float(r["mv_m"]) if "mv_m" in r else None,
                                       float(r["mono_m"]) if "mono_m" in r else None))
                except (KeyError, ValueError, TypeError) as e:
                    fail(f"{path}:{i + 2}: {e}")
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return frames


def frame_l1(fr, k=0):
    return sum(abs(c[k] - c[1]) for c in fr["cols"]) / len(fr["cols"])


def paired(fg, a, b, tag, tau=1.0, resamples=2000):
    """R@tau difference a - b (points) on one test set from the two results' per-frame errors,
    and its 95 % bootstrap interval over floors (frames paired by scene and chunk); None if a
    result is missing."""
    ea, eb = fg.evals.get((a, tag)), fg.evals.get((b, tag))
    if ea is None or eb is None:
        return None

    def hits(e):
        it = e["items"]
        return {(sc, i): err < tau for sc, i, err in zip(it["scene"], it["index"], it["error_m"])}

    ia, ib = hits(ea), hits(eb)
    if ia.keys() != ib.keys():
        fail(f"eval_{a}_{tag}.json and eval_{b}_{tag}.json hold different frames")
    floors = defaultdict(list)
    for k in ia:
        floors[k[0]].append(ia[k] - ib[k])
    names = sorted(floors)
    diff = 100 * mean(d for n in names for d in floors[n])
    rng = random.Random(0)
    boots = []
    for _ in range(resamples):
        pick = [floors[rng.choice(names)] for _ in names]
        boots.append(100 * mean(d for f in pick for d in f))
    boots.sort()
    return diff, boots[int(0.025 * resamples)], boots[int(0.975 * resamples) - 1]


def fmt_paired(p):
    return "not run" if p is None else f"{p[0]:+.1f} [{p[1]:+.1f}, {p[2]:+.1f}]"


def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else float("nan")


def pct(x):
    return f"{100 * x:.1f}"


class Figures:
    """What the diagnosis measured, read from OUT_DIR."""

    def __init__(self, out):
        self.out = out
        self.evals = {}
        for key, _ in ROWS:
            for s in ("f", "g"):
                p = out / f"eval_{key}_{s}.json"
                if p.is_file():
                    self.evals[(key, s)] = load_json(p)
        for key, tag in (("s", "wide"), ("m_s8_wide", "wide"), ("s", "320"), ("m320_s4", "320")):
            p = out / f"eval_{key}_{tag}.json"
            if p.is_file():
                self.evals[(key, tag)] = load_json(p)
        self.posefree = {k: load_json(out / f"posefree_{k}_f.json")
                         for k in ("m_s8", "m_s4", "m_s4d")
                         if (out / f"posefree_{k}_f.json").is_file()}
        self.oracle = {p.stem[len("oracle_"):]: load_json(p) for p in out.glob("oracle_*.json")}
        c = out / "columns_summary.json"
        self.cache = load_json(c) if c.is_file() else {}
        g = out / "geometry.json"
        self.geometry = {x["set"]: x for x in load_json(g)} if g.is_file() else {}



def model_table(fg):
    lines = ["| model | columns | R@1m synth_f | R@1m synth_g | L1 synth_f, m | L1 synth_g, m | "
             "R@1m synth_f, sources at the reference |", "|---|---:|---:|---:|---:|---:|---:|"]
    for key, label in ROWS:
        if (key, "f") not in fg.evals or (key, "g") not in fg.evals:
            lines.append(f"| {label} | not run | | | | | |")
            continue
        f, g = fg.evals[(key, "f")], fg.evals[(key, "g")]
        pf = fg.posefree.get(key)
        conv = "" if f.get("converged", True) else " (not converged)"
        lines.append(f"| {label}{conv} | {f['columns']} | {pct(f['recall_1m'])} | "
                     f"{pct(g['recall_1m'])} | {f['l1_m']:.3f} | {g['l1_m']:.3f} | "
                     f"{pct(pf['recall_1m']) if pf else '-'} |")
    for c in (20, 40):
        of, og = fg.oracle.get(f"{c}_f"), fg.oracle.get(f"{c}_g")
        if of and og:
            lines.append(f"| Oracle (true depth) | {c} | {pct(of['recall_1m'])} | "
                         f"{pct(og['recall_1m'])} | 0 | 0 | |")
    n = fg.evals[("s", "f")]["n"] if ("s", "f") in fg.evals else "?"
    lines.append(f"\n{n} test frames per set (12 floors), one seed; the multi-view nets start from "
                 "F3Loc_s's trunk, as the bench's F3Loc_m does.")
    return lines


def alt_table(fg):
    """The same nets where the cost volume gets more parallax or more columns."""
    alt = [("wide", "views twice as far apart (160 x 120)", "m_s8_wide", ("20_wide",)),
           ("320", "320 x 240 images, m stride 4 (layer1)", "m320_s4", ("80_320",))]
    rows = []
    for tag, what, m, oracles in alt:
        js, jm = fg.evals.get(("s", tag)), fg.evals.get((m, tag))
        if not (js and jm):
            continue
        orc = ", ".join(f"{pct(fg.oracle[o]['recall_1m'])} ({o.split('_')[0]} columns)"
                        for o in oracles if o in fg.oracle)
        rows.append(f"| synth_f, {what} | {pct(js['recall_1m'])} ({js['l1_m']:.3f} m) | "
                    f"{pct(jm['recall_1m'])} ({jm['l1_m']:.3f} m, {jm['columns']} columns) | "
                    f"{orc} |")
    if not rows:
        return []
    return ["| test set | F3Loc_s R@1m (L1) | F3Loc_m R@1m (L1) | oracle R@1m |",
            "|---|---:|---:|---|"] + rows + [
        "\nF3Loc_s is the bench's (trained on synth_f at 160 x 120; at 320 x 240 its input is "
        "resized to 160 x 120)."]


def column_stats(fg, key, s):
    """From one --dump-columns file: mean L1 per fifth of the image, the share of columns within
    10 % of the true depth, per-frame L1, and for fusion models the selector's figures. Cached in
    OUT_DIR/columns_summary.json, so that a results archive without the dumps still renders."""
    name = f"{key}_{s}"
    p = fg.out / f"columns_{name}.csv"
    if not p.is_file():
        return fg.cache.get(name)
    fr = load_columns(p)
    bins = defaultdict(list)
    for f in fr.values():
        n_c = len(f["cols"])
        for c, col in enumerate(f["cols"]):
            bins[min(4, c * 5 // n_c)].append(abs(col[0] - col[1]))
    st = {"fifths": [mean(bins[b]) for b in range(5)],
          "within_10pct": mean(abs(c[0] - c[1]) <= 0.1 * c[1] for f in fr.values()
                               for c in f["cols"]),
          "frame_l1": {f"{f['id'][0]}/{f['id'][1]}": round(frame_l1(f), 4)
                       for f in fr.values()}}
    if fr and next(iter(fr.values()))["cols"][0][2] is not None:
        w = [f["cols"][0][2] for f in fr.values()]
        mv_l1 = [frame_l1(f, 3) for f in fr.values()]
        mono_l1 = [frame_l1(f, 4) for f in fr.values()]
        mv_right = [x < y for x, y in zip(mv_l1, mono_l1)]
        st["selector"] = {
            "w_mv": mean(w), "w_mv_above_half": mean(x > 0.5 for x in w),
            "mv_right": mean(mv_right),
            "agree": mean((x > 0.5) == r for x, r in zip(w, mv_right)),
            "l1_fused": mean(frame_l1(f) for f in fr.values()), "l1_mono": mean(mono_l1),
            "l1_mv": mean(mv_l1), "l1_best": mean(min(x, y) for x, y in zip(mv_l1, mono_l1))}
    fg.cache[name] = st
    return st


def column_tables(fg):
    lines = []
    for s in "fg":
        stats = {k: column_stats(fg, k, s) for k in ("s", "m_s8", "m_s4", "m_s4d")}
        stats = {k: v for k, v in stats.items() if v}
        if "s" not in stats or len(stats) < 2:
            continue
        lines += [f"Per-column L1 (m) on synth_{s} by position in the image (left to right "
                  "fifths), the share of columns within 10 % of the true depth, and the share of "
                  "frames where the multi-view net's L1 is below the single-frame net's:", "",
                  "| model | " + " | ".join(f"{i + 1}/5" for i in range(5)) +
                  " | columns within 10 % | frames where m < s |", "|---|" + "---:|" * 7]
        s_l1 = stats["s"]["frame_l1"]
        for k, st in stats.items():
            better = "-" if k == "s" else (
                f"{mean(v < s_l1[f] for f, v in st['frame_l1'].items()):.2f}")
            lines.append(f"| {k} | " + " | ".join(f"{x:.3f}" for x in st["fifths"]) +
                         f" | {st['within_10pct']:.2f} | {better} |")
        lines.append("")
    return lines


def selector_lines(fg):
    lines = []
    for key in ("f_s8", "f_s4", "f_s4d", "f_s8_g"):
        for s in "fg":
            st = column_stats(fg, key, s)
            if not st or "selector" not in st:
                continue
            x = st["selector"]
            lines.append(
                f"- {key} on synth_{s}: mean w_mv {x['w_mv']:.2f} (above 0.5 in "
                f"{x['w_mv_above_half']:.2f} of frames); the multi-view branch has the lower L1 "
                f"in {x['mv_right']:.2f} of frames; the selector favours the better branch in "
                f"{x['agree']:.2f}; L1 fused {x['l1_fused']:.3f} m, mono {x['l1_mono']:.3f}, "
                f"multi-view {x['l1_mv']:.3f}, the better branch per frame {x['l1_best']:.3f}")
    return lines


def geometry_lines(fg):
    if not fg.geometry:
        return []
    lines = ["| set | median baseline, view 0 / 1 / 2 to the reference, m | median parallax, "
             "view 0, px | +10 % depth moves (median px) by fifth of the image, left to right | "
             "+10 % depth moves (median, feature columns) at 20 / 40 / 160 columns | "
             "perfect features: columns within 10 % at 20 / 40 / 80 / 160 columns |",
             "|---|---|---:|---|---|---|"]
    for name, g in fg.geometry.items():
        pc = g["per_columns"]
        lines.append(
            f"| {name} | " + " / ".join(f"{b:.2f}" for b in g["baseline_median_m"]) +
            f" | {g['parallax_median_px'][0]:.1f} at {g['width']} px | " +
            " / ".join(f"{x:.2f}" for x in g.get("shift_10pct_median_px_by_fifth", [])) + " | " +
            " / ".join(f"{pc[c]['shift_10pct_median_columns']:.2f}" for c in ("20", "40", "160")
                       if c in pc) + " | " +
            " / ".join(f"{pc[c]['perfect_within_10pct']:.2f}" for c in ("20", "40", "80", "160")
                       if c in pc) + " |")
    lines.append("\nPerfect features: each source column's feature is the world point its ray hits "
                 "(interpolated linearly between feature columns), the best of 128 depth "
                 "hypotheses wins (scripts/mv_geometry.py). The linear interpolation resolves "
                 "shifts far below one feature column exactly, which learned features do not: "
                 "read it as an optimistic bound, the column shifts as what a cost volume of "
                 "learned features has to work with.")
    return lines


def fifth_l1(fg, key, s="f"):
    """(centre fifth, the two edge fifths) mean column L1 of a dump, or None."""
    st = column_stats(fg, key, s)
    if not st:
        return None
    f = st["fifths"]
    return f[2], (f[0] + f[4]) / 2


def readme_block(fg):
    """At most 12 lines: the key rows and the sentences that follow from them."""
    rows = [("s", "F3Loc_s", "f"), ("m_s8", "F3Loc_m, stride 8 (the bench's)", "f"),
            ("m_s4d", "F3Loc_m, stride 4 (layer2 dilated)", "f"),
            ("f_s8", "F3Loc_f over F3Loc_s and F3Loc_m stride 8", "f"),
            ("s_more", "F3Loc_s, 4 x the training chunks", "f"),
            ("m_s8_more", "F3Loc_m, stride 8, 4 x the training chunks", "f"),
            ("f_more", "F3Loc_f over both, 4 x the training chunks", "f")]
    lines = ["| one seed | columns | R@1 m synth_f | R@1 m synth_g | L1 synth_f, centre / edge "
             "fifths of the image |", "|---|---:|---:|---:|---|"]
    for key, label, _ in rows:
        f, g = fg.evals.get((key, "f")), fg.evals.get((key, "g"))
        if f and g:
            fl = fifth_l1(fg, key)
            lines.append(f"| {label} | {f['columns']} | {pct(f['recall_1m'])} | "
                         f"{pct(g['recall_1m'])} | " +
                         (f"{fl[0]:.3f} / {fl[1]:.3f} m" if fl else "-") + " |")
    m320, s320 = fg.evals.get(("m320_s4", "320")), fg.evals.get(("s", "320"))
    if m320 and s320:
        lines.append(f"| 320 x 240: F3Loc_m stride 4 (F3Loc_s at 160 x 120) | {m320['columns']} | "
                     f"{pct(m320['recall_1m'])} ({pct(s320['recall_1m'])}) | - | - |")
    text = []
    geo = fg.geometry.get("data/synth_f")
    if geo and "shift_10pct_median_px_by_fifth" in geo:
        pc, by = geo["per_columns"], geo["shift_10pct_median_px_by_fifth"]
        unresolved = pc["20"]["share_under_half_column"]
        text.append(
            f"On synth_f's chunks a 10 % depth change moves a source projection by a median "
            f"{by[2]:.2f} px (of {geo['width']}) in the centre fifth of the image and "
            f"{(by[0] + by[4]) / 2:.2f} px in the edge fifths: "
            f"{pc['20']['shift_10pct_median_columns']:.2f} feature columns at 20 columns, "
            f"{pc['40']['shift_10pct_median_columns']:.2f} at 40 and "
            f"{pc['160']['shift_10pct_median_columns']:.2f} at 160 (F3Loc's count); "
            f"{unresolved:.0%} of (column, view) pairs move under half a column at 20 columns "
            f"({pc['160']['share_under_half_column']:.0%} at 160).")
        wide = fg.geometry.get("data_mv_wide/synth_f")
        if wide and "shift_10pct_median_px_by_fifth" in wide:
            wb = wide["shift_10pct_median_px_by_fifth"]
            text.append(f"With the views twice as far apart (experiments/data/mv_wide.yaml) it is "
                        f"{wb[2]:.2f} px and {(wb[0] + wb[4]) / 2:.2f} px.")
    comp = [("stride 4 (layer2 dilated) − stride 8", "m_s4d", "m_s8", "f"),
            ("F3Loc_m − F3Loc_s", "m_s8", "s", "f"),
            ("F3Loc_f − F3Loc_s", "f_s8", "s", "f"),
            ("4 x the chunks − the bench's data: F3Loc_m", "m_s8_more", "m_s8", "f"),
            ("F3Loc_s", "s_more", "s", "f"),
            ("both on 4 x the chunks: F3Loc_m − F3Loc_s", "m_s8_more", "s_more", "f"),
            ("F3Loc_f − F3Loc_s", "f_more", "s_more", "f"),
            ("views twice as far apart, F3Loc_m − F3Loc_s", "m_s8_wide", "s", "wide"),
            ("at 320 x 240, F3Loc_m − F3Loc_s", "m320_s4", "s", "320")]
    parts = []
    for label, a, b, tag in comp:
        p = paired(fg, a, b, tag)
        if p is not None:
            parts.append(f"{label} {fmt_paired(p)}")
    if parts:
        text.append("R@1 m on synth_f, points, 95 % interval over floors (one seed): " +
                    "; ".join(parts) + ". All runs, the fusion's choices, the geometry: "
                    "[docs/results/bench/mv_diagnosis.md](docs/results/bench/mv_diagnosis.md).")
    return lines + ([""] + [" ".join(text)] if text else [])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--page", type=pathlib.Path)
    ap.add_argument("--readme", type=pathlib.Path)
    args = ap.parse_args()
    if not args.out.is_dir():
        fail(f"{args.out}: not a folder")
    fg = Figures(args.out)
    page = ["# Multi-view diagnosis (bench, one seed)", "",
            "<!-- generated by scripts/mv_diagnosis.sh; do not edit by hand -->", "",
            "Made by `scripts/mv_diagnosis.sh` on the bench's data: short runs, one seed each, "
            "every multi-view net started from the run folder's F3Loc_s trunk (as the bench's "
            "F3Loc_m is), the fusions train their selector only; what each stage is: the "
            "script's header. The JSON results are in `docs/results/bench/mvdiag/`.", ""]
    page += model_table(fg) + [""] + alt_table(fg) + [""] + column_tables(fg)
    page += ["What the fusion's selector chose (per frame; a branch is right where its L1 over "
             "the columns is lower):", ""] + selector_lines(fg) + [""]
    page += ["Paired R@1 m differences, points, 95 % bootstrap interval over the test floors "
             "(one seed each, so training noise is not in it):", ""]
    for label, a, b, tag in [("F3Loc_m stride 4 − stride 8, synth_f", "m_s4", "m_s8", "f"),
                             ("F3Loc_m stride 4 − stride 8, synth_g", "m_s4", "m_s8", "g"),
                             ("F3Loc_m stride 4 − F3Loc_s, synth_f", "m_s4", "s", "f"),
                             ("F3Loc_f (stride 4) − F3Loc_s, synth_f", "f_s4", "s", "f"),
                             ("F3Loc_f (stride 4) − F3Loc_s, synth_g", "f_s4", "s", "g"),
                             ("F3Loc_f (stride 8, selector on synth_g) − F3Loc_s, synth_g",
                              "f_s8_g", "s", "g"),
                             ("F3Loc_m, 4 x the chunks − F3Loc_m, synth_f", "m_s8_more", "m_s8", "f"),
                             ("F3Loc_m, 4 x the chunks − F3Loc_s, synth_f", "m_s8_more", "s", "f"),
                             ("F3Loc_s, 4 x the chunks − F3Loc_s, synth_f", "s_more", "s", "f"),
                             ("F3Loc_m − F3Loc_s, both on 4 x the chunks, synth_f", "m_s8_more",
                              "s_more", "f"),
                             ("F3Loc_f − F3Loc_s, both on 4 x the chunks, synth_f", "f_more",
                              "s_more", "f"),
                             ("F3Loc_f − F3Loc_s, both on 4 x the chunks, synth_g", "f_more",
                              "s_more", "g"),
                             ("F3Loc_m, half the floors − F3Loc_m, synth_f", "m_s8_half", "m_s8", "f"),
                             ("wide spacing: F3Loc_m − F3Loc_s", "m_s8_wide", "s", "wide"),
                             ("320 x 240: F3Loc_m stride 4 − F3Loc_s", "m320_s4", "s", "320")]:
        page.append(f"- {label}: {fmt_paired(paired(fg, a, b, tag))}")
    page += ["", "## Geometry of the chunks", ""] + geometry_lines(fg)
    text = "\n".join(page) + "\n"
    print(text)
    if args.page:
        tmp = args.page.with_suffix(".tmp")
        tmp.write_text(text)
        tmp.replace(args.page)
    block = readme_block(fg)  # (reads the dumps it needs into the cache)
    if fg.cache:
        tmp = args.out / "columns_summary.json.tmp"
        tmp.write_text(json.dumps(fg.cache, sort_keys=True) + "\n")
        tmp.replace(args.out / "columns_summary.json")
    if args.readme:
        if len(block) > 12:
            fail(f"the README block has {len(block)} lines, more than 12")
        src = args.readme.read_text()
        b, e = "<!-- mv:begin -->", "<!-- mv:end -->"
        if b not in src or e not in src:
            fail(f"{args.readme}: no {b} / {e} markers")
        new = src[:src.index(b) + len(b)] + "\n" + "\n".join(block) + "\n" + src[src.index(e):]
        tmp = args.readme.with_suffix(".tmp")
        tmp.write_text(new)
        tmp.replace(args.readme)


if __name__ == "__main__":
    main()
