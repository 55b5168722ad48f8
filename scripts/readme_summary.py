#!/usr/bin/env python3
"""The README's results summary, generated from the bench's committed tables.

Reads docs/results/<preset>/table1.csv and comparisons.csv (written by `floc tables`, copied by
scripts/update_readme_results.sh) and prints a Markdown block: the main rows of Table 1 at R@1 m
(mean +- std over seeds, n frames and floors), the headline comparisons with their verdicts,
which follow from each interval (above 0: supported, below: contradicted, else not resolved),
and the room prior's comparisons (every table, against the same weights without the prior).
Usage: scripts/readme_summary.py docs/results/bench
"""
import csv
import sys

ROWS = ["F3Loc_s", "Ours_s", "F3Loc_m", "Ours_m", "F3Loc_f", "Ours_f"]
REFERENCE = ("Constant depth", "Oracle at F3Loc_s", "F3Loc_s + room prior", "F3Loc_s, the weights",
             "Ours_s + room prior", "Ours_s, the weights")
PAIRS = [("Ours_s", "F3Loc_s"), ("Ours_m", "F3Loc_m"), ("Ours_f", "F3Loc_f")]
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
            out.append(f"{float(r['diff_mean']):+.1f} [{lo:+.1f}, {hi:+.1f}]: {verdict(lo, hi)}")
        print(f"| {a} > {b} | {out[0]} | {out[1]} |")
    prior = [r for r in comp if "room prior" in r["method_a"] and r["metric"] in PRIOR_METRICS]
    if prior:
        print()
        print("| the room prior (true type, or an image classifier's), A − B in points | set | metric | A − B [95 % interval] | verdict |")
        print("|---|---|---|---|---|")
        for r in prior:
            lo, hi = float(r["ci_low"]), float(r["ci_high"])
            print(f"| {r['table']}: {r['method_a']} − {r['method_b']} | {r['set']} | "
                  f"{PRIOR_METRICS[r['metric']]} | {float(r['diff_mean']):+.1f} [{lo:+.1f}, {hi:+.1f}] | "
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
                  f"{float(r['diff_mean']):+.1f} [{lo:+.1f}, {hi:+.1f}] | {verdict(lo, hi)} |")


main()
