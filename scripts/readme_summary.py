#!/usr/bin/env python3
"""The README's results summary, generated from the bench's committed tables.

Reads docs/results/<preset>/table1.csv and comparisons.csv (written by `floc tables`, copied by
scripts/update_readme_results.sh) and prints a Markdown block: the main rows of Table 1 at R@1 m
(mean +- std over seeds, n frames and floors), the headline comparisons with their verdicts,
which follow from each interval (above 0: supported, below: contradicted, else not resolved),
the room prior's comparisons (every table, against the same weights without the prior), and the
answer to the paper's title question at each trunk depth: the room-type control, Ours and
scratch compared (Table 1 and table1_deep).
Usage: scripts/readme_summary.py docs/results/bench
"""
import csv
import sys

ROWS = ["F3Loc_s", "Ours_s", "F3Loc_m", "Ours_m", "F3Loc_f", "Ours_f"]
REFERENCE = ("Constant depth", "Oracle at F3Loc_s", "F3Loc_s + room prior", "F3Loc_s, the weights",
             "Ours_s + room prior", "Ours_s, the weights")
PAIRS = [("Ours_s", "F3Loc_s"), ("Ours_m", "F3Loc_m"), ("Ours_f", "F3Loc_f"),
         ("F3Loc_m", "F3Loc_s"), ("F3Loc_f", "F3Loc_s")]  # the last two: F3Loc's own ordering
PRIOR_METRICS = {"recall_1m": "R@1 m", "success_0.2m": "success at 0.2 m",
                 "success_1.0m_h10": "R@1 m after 10 frames"}


def fail(msg):
    sys.stderr.write(f"readme_summary.py: {msg}\n")
    sys.exit(2)


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def cell(rows, method, s):
    for r in rows:
        if r["method"] == method and r["set"] == s and r["metric"] == "recall_1m":
            seeded = r["seeds"] != "1"
            std = f" ± {float(r['std']):.1f}" if seeded else ""
            seeds = f"{r['seeds']} seeds, " if seeded else ""
            return f"{float(r['mean']):.1f}{std} ({seeds}n {r['n']}, {r['floors']} floors)"
    return "-"


def verdict(lo, hi):
    return "supported" if lo > 0 else "contradicted" if hi < 0 else "not resolved"


# The title question: per trunk depth, its table, the scratch row and the Ours row (the control
# is the row whose label starts with CONTROL).
DEPTHS = [("table1", "layer2 (20 columns)", "F3Loc_s", "Ours_s", ""),
          ("table1_deep", "layer4 (10 columns)", "F3Loc_s (trunk to layer4)",
           "Ours_s (trunk to layer4)", "")]
# And at trunk depth 4 on a part of the training floors (the label_fractions table).
for _frac in ("1/8", "1/4", "1/2"):
    _s = f", {_frac} of the training floors"
    DEPTHS.append(("label_fractions", f"layer4, {_frac} of the floors",
                   "F3Loc_s (trunk to layer4)" + _s, "Ours_s (trunk to layer4)" + _s, _s))
CONTROL = "Room-type supervised_s"


def fmt_diff(r):
    lo, hi = float(r["ci_low"]), float(r["ci_high"])
    return f"{float(r['diff_mean']):+.1f} [{lo:+.1f}, {hi:+.1f}]"


def title_question(d, comp):
    """The 'Can room style knowledge help?' block: a table and one generated sentence per depth."""
    lines = []
    sentences = []
    for table, depth, scratch, ours, suffix in DEPTHS:
        try:
            rows = read_optional(f"{d}/{table}.csv")
        except FileNotFoundError:
            continue
        control = next((r["method"] for r in rows
                        if r["method"].startswith(CONTROL) and r["method"].endswith(suffix)), None)
        if control is None:
            continue

        def seeds(m):
            hit = [r for r in rows if r["method"] == m and r["metric"] == "recall_1m"]
            return hit[0]["seeds"] if hit else "0"

        def find(a, b, s, metric):
            hit = [r for r in comp if r["table"] == table and r["set"] == s and r["metric"] == metric
                   and r["method_a"] == a and r["method_b"] == b]
            return hit[0] if hit else None

        pairs = [("control − scratch", control, scratch), ("Ours − scratch", ours, scratch),
                 ("Ours − control", ours, control)]
        for name, a, b in pairs:
            cells = []
            # With one seed on a side the interval leaves out training noise: a resolved verdict
            # says so.
            one_seed = "1" in (seeds(a), seeds(b))
            for s in ("f", "g"):
                for metric in ("recall_1m", "recall_0.5m"):
                    r = find(a, b, s, metric)
                    if not r:
                        cells.append("not run")
                        continue
                    v = verdict(float(r["ci_low"]), float(r["ci_high"]))
                    if one_seed and v != "not resolved":
                        v += " at one seed"
                    cells.append(f"{fmt_diff(r)} {v}")
            lines.append(f"| {depth} | {name} | {seeds(a)} / {seeds(b)} | " + " | ".join(cells) + " |")
        # The headroom: scratch against the oracle at the same column count (R@1 m, synth_f).
        def mean(m, s="f"):
            hit = [r for r in rows if r["method"] == m and r["set"] == s and r["metric"] == "recall_1m"]
            return float(hit[0]["mean"]) if hit else None
        oracle = next((r["method"] for r in rows if r["method"].startswith("Oracle at")
                       and "room prior" not in r["method"] and "F3Loc_m" not in r["method"]), None)
        if oracle and mean(oracle) and mean(scratch) is not None:
            sentences.append(f"At the {depth} trunk scratch is at {mean(scratch):.1f} % R@1 m on "
                             f"synth_f, the oracle at its column count at {mean(oracle):.1f} %: "
                             f"{mean(oracle) - mean(scratch):.1f} points of headroom.")
        gains = {s: find(control, scratch, s, "recall_1m") for s in ("f", "g")}
        seen = [s for s, r in gains.items() if r and float(r["ci_low"]) > 0]
        below = [s for s, r in gains.items() if r and float(r["ci_high"]) < 0]
        caveat = (f" (control at {seeds(control)}, scratch at {seeds(scratch)} of 3 seeds"
                  + ("; with one seed the interval leaves out training noise)"
                     if "1" in (seeds(control), seeds(scratch)) else ")"))
        if not any(gains.values()):
            continue  # not run at this depth or fraction yet: no row, no sentence
        elif not seen:
            where = ("below 0 on " + " and ".join(
                f"synth_{s} ({fmt_diff(gains[s])})" for s in below) + (
                    " and not resolved on the other set" if len(below) == 1 else "")
                     if below else "not resolved on either set")
            sentences.append(
                f"At the {depth} trunk, control − scratch (R@1 m) is {where}{caveat}: this bench "
                f"does not register room knowledge in the encoder there, so Ours' share of it is "
                f"undefined.")
        else:
            parts = []
            for s in seen:
                o = find(ours, scratch, s, "recall_1m")
                share = (f"Ours reaches {100 * float(o['diff_mean']) / float(gains[s]['diff_mean']):.0f} % "
                         f"of it ({fmt_diff(o)})" if o else "Ours not run")
                parts.append(f"synth_{s} {fmt_diff(gains[s])}, {share}")
            sentences.append(f"At the {depth} trunk the control gains over scratch (R@1 m) on "
                             + "; ".join(parts) + caveat + ".")
    evidence = [r for r in comp if r["table"] == "table1" and r["metric"] == "recall_1m"
                and r["method_a"].startswith("Ours_s + room prior (room discriminator")
                and r["method_b"].startswith("Ours_s, the weights")]
    if evidence:
        sentences.append(
            "Used as evidence in the localizer instead (the room prior fed by the room "
            "discriminator: room style clusters named by the map's room labels, no labelled image), "
            "Ours_s − the same weights without the prior (R@1 m): "
            + ", ".join(f"synth_{r['set']} {fmt_diff(r)} "
                        f"{verdict(float(r['ci_low']), float(r['ci_high']))}" for r in evidence)
            + ".")
    if not lines:
        return
    print()
    print("**Can room style knowledge help?** The room-type supervised pre-training (it uses room "
          "labels) is the positive control: what room knowledge in the encoder can give on this "
          "bench. A − B in points, 95 % interval (comparisons.csv).")
    print()
    print("| trunk | A − B | seeds A / B | synth_f R@1 m | synth_f R@0.5 m | synth_g R@1 m | synth_g R@0.5 m |")
    print("|---|---|---|---|---|---|---|")
    for line in lines:
        print(line)
    print()
    print(" ".join(sentences))


def read_optional(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) != 2:
        fail("usage: readme_summary.py docs/results/<preset>")
    d = sys.argv[1]
    t1 = read(f"{d}/table1.csv")
    comp = read(f"{d}/comparisons.csv")
    methods = ROWS + sorted({r["method"] for r in t1 if r["method"].startswith(REFERENCE)})
    print("| Table 1, R@1 m (%) | synth_f | synth_g |")
    print("|---|---:|---:|")
    for m in methods:
        print(f"| {m} | {cell(t1, m, 'f')} | {cell(t1, m, 'g')} |")
    print()
    print("| claim (R@1 m, A − B, points) | synth_f | synth_g |")
    print("|---|---|---|")
    for a, b in PAIRS:
        out = []
        for s in ("f", "g"):
            hit = [r for r in comp if r["table"] == "table1" and r["set"] == s
                   and r["metric"] == "recall_1m" and r["method_a"] == a and r["method_b"] == b]
            if not hit:
                out.append("no comparison")
                continue
            r = hit[0]
            lo, hi = float(r["ci_low"]), float(r["ci_high"])
            out.append(f"{fmt_diff(r)}: {verdict(lo, hi)}")
        print(f"| {a} > {b} | {out[0]} | {out[1]} |")
    title_question(d, comp)
    prior = [r for r in comp if "room prior" in r["method_a"] and r["metric"] in PRIOR_METRICS]
    if prior:
        print()
        print("| the room prior (true type, or an image classifier's), A − B in points | set | metric | A − B [95 % interval] | verdict |")
        print("|---|---|---|---|---|")
        for r in prior:
            lo, hi = float(r["ci_low"]), float(r["ci_high"])
            print(f"| {r['table']}: {r['method_a']} − {r['method_b']} | {r['set']} | "
                  f"{PRIOR_METRICS[r['metric']]} | {fmt_diff(r)} | "
                  f"{verdict(lo, hi)} |")

    sweep = f"{d}/room_prior/tables/comparisons.csv"
    try:
        rows = list(csv.DictReader(open(sweep, newline="")))
    except OSError:
        rows = []
    if rows:
        print()
        print("| layout.repetition of the test floors | A − B | R@1 m, A − B [95 % interval] | verdict |")
        print("|---|---|---|---|")
        for r in rows:
            if r["metric"] != "recall_1m":
                continue
            lo, hi = float(r["ci_low"]), float(r["ci_high"])
            print(f"| {r['table'].removeprefix('rep_')} | {r['method_a']} − {r['method_b']} | "
                  f"{fmt_diff(r)} | {verdict(lo, hi)} |")


main()
