#!/usr/bin/env python3
"""What one seed of every row costs, from a reproduce.sh stages.tsv.

stages.tsv has one line per stage run (a stage that ran twice has two lines, and seed k > 0 of a
stage is named with "@k" in it). This script takes, for every stage and seed, the CPU seconds of
its last line divided by the threads (2 on the bench: about the wall time of a stage that had
both cores to itself, and unlike the wall time not inflated by stops or by work beside it), and
then, per stage kind (the name without "@k"), the median over the seeds that have one. The sum
of those medians is the stage time of one seed of every row. Lines without CPU seconds (logged
before that column existed) are left out, and so are lines whose machine column contains an
--exclude-machine text.

Usage: scripts/stage_budget.py STAGES.TSV [--threads 2] [--exclude-machine TEXT]
                               [--group 'LABEL=substr,substr' ...] [--list]
  --group  stage kinds whose name contains one of the substrings go to LABEL (the first group
           that matches); the others go to "other rows"
  --list   also print every stage kind with its per-seed figures
"""
import argparse
import csv
import math
import re
import statistics
import sys
from collections import OrderedDict, defaultdict


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("stages")
    p.add_argument("--threads", type=float, default=2.0)
    p.add_argument("--exclude-machine", default=None)
    p.add_argument("--group", action="append", default=[])
    p.add_argument("--list", action="store_true")
    a = p.parse_args()
    if a.threads <= 0:
        sys.exit("stage_budget.py: --threads must be positive")

    groups = OrderedDict()
    for g in a.group:
        if "=" not in g:
            sys.exit(f"stage_budget.py: --group '{g}': expected LABEL=substr,substr")
        label, subs = g.split("=", 1)
        groups[label] = [s for s in subs.split(",") if s]

    try:
        f = open(a.stages, newline="")
    except OSError as e:
        sys.exit(f"stage_budget.py: {a.stages}: {e.strerror}")
    with f:
        rows = list(csv.reader(f, delimiter="\t"))
    if not rows or rows[0][:2] != ["stage", "seconds"]:
        sys.exit(f"stage_budget.py: {a.stages}:1: expected a header 'stage<TAB>seconds...'")
    if len(rows[0]) < 3 or rows[0][2] != "cpu_seconds":
        sys.exit(f"stage_budget.py: {a.stages}:1: no cpu_seconds column")

    # kind -> {seed: CPU seconds / threads of its last usable line}
    per_kind = defaultdict(dict)
    skipped = set()
    for i, r in enumerate(rows[1:], start=2):
        if len(r) < 2:
            sys.exit(f"stage_budget.py: {a.stages}:{i}: malformed line")
        name = r[0]
        m = re.search(r"@(\d+)", name)
        seed = int(m.group(1)) if m else 0
        kind = re.sub(r"@\d+", "", name)
        cpu = r[2] if len(r) > 2 else ""
        machine = r[3] if len(r) > 3 else ""
        if cpu == "" or (a.exclude_machine and a.exclude_machine in machine):
            skipped.add(kind)
            continue
        try:
            v = float(cpu)
        except ValueError:
            sys.exit(f"stage_budget.py: {a.stages}:{i}: cpu_seconds '{cpu}' is not a number")
        if not math.isfinite(v) or v < 0:
            sys.exit(f"stage_budget.py: {a.stages}:{i}: cpu_seconds '{cpu}' is not a time")
        per_kind[kind][seed] = v / a.threads

    def group_of(kind):
        for label, subs in groups.items():
            if any(s in kind for s in subs):
                return label
        return "other rows"

    totals = OrderedDict((label, [0.0, 0.0, 0.0, 0]) for label in list(groups) + ["other rows"])
    for kind, seeds in sorted(per_kind.items()):
        vals = list(seeds.values())
        t = totals[group_of(kind)]
        t[0] += statistics.median(vals)
        t[1] += min(vals)
        t[2] += max(vals)
        t[3] += 1
        if a.list:
            figs = " ".join(f"seed {s}: {v:.0f}" for s, v in sorted(seeds.items()))
            print(f"{statistics.median(vals):8.0f} s  {kind}  ({figs})")

    print(f"One seed of every row, from {a.stages} (CPU seconds / {a.threads:g} of each stage's "
          "last line; per stage kind the median over its seeds, and the sums of the per-kind "
          "minimum and maximum):")
    print("| rows | stage kinds | median (h) | min (h) | max (h) |")
    print("|---|---:|---:|---:|---:|")
    all_t = [0.0, 0.0, 0.0, 0]
    for label, t in totals.items():
        if t[3] == 0:
            continue
        print(f"| {label} | {t[3]} | {t[0] / 3600:.2f} | {t[1] / 3600:.2f} | {t[2] / 3600:.2f} |")
        for j in range(4):
            all_t[j] += t[j]
    print(f"| all | {all_t[3]} | {all_t[0] / 3600:.2f} | {all_t[1] / 3600:.2f} | "
          f"{all_t[2] / 3600:.2f} |")
    missing = sorted(k for k in skipped if k not in per_kind)
    if missing:
        print(f"Stage kinds with no usable line (left out): {', '.join(missing)}")


if __name__ == "__main__":
    main()
