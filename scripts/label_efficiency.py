#!/usr/bin/env python3
"""The label-efficiency curve's data, from the bench's committed label_efficiency table.

Reads docs/results/<preset>/label_fractions.csv, the table `floc tables` writes
(label_fractions in experiments/tables.yaml: one row per method and fraction of the training
floors, its label ending in ", <fraction> of the training floors"), and writes
  <dir>/label_efficiency.csv        fraction,method,set,metric,mean,std,seeds,n
  <dir>/label_efficiency_bands_<set>.csv  x,series,mean,low,high for `floc figure-bands`, one
                                    file (one figure) per test set, synth_f and synth_g, so that
                                    each figure has one line per method (R@1 m; the band is the
                                    95 % t-interval of the mean over seeds, a point for one seed)
Rows without a result are left out. Usage: scripts/label_efficiency.py docs/results/bench
"""
import csv
import os
import re
import sys

FRACTIONS = {"1/8": 0.125, "1/4": 0.25, "1/2": 0.5, "all": 1.0}
# Two-sided 95 % Student t quantiles by degrees of freedom (seeds - 1).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
LABEL = re.compile(r"^(.*), (1/8|1/4|1/2|all) of the training floors$")


def fail(msg):
    sys.stderr.write(f"label_efficiency.py: {msg}\n")
    sys.exit(2)


def main():
    if len(sys.argv) != 2:
        fail("usage: label_efficiency.py docs/results/<preset>")
    d = sys.argv[1]
    src = f"{d}/label_fractions.csv"
    try:
        rows = list(csv.DictReader(open(src, newline="")))
    except OSError as e:
        fail(f"{src}: {e.strerror}")
    out, bands = [], {"f": [], "g": []}
    for r in rows:
        m = LABEL.match(r["method"])
        if not m:
            fail(f"{src}: row '{r['method']}' does not end in ', <1/8|1/4|1/2|all> of the training floors'")
        if r["mean"] in ("", "nan") or r["seeds"] in ("", "0"):
            continue
        method, frac = m.group(1), FRACTIONS[m.group(2)]
        out.append({"fraction": frac, "method": method, "set": r["set"], "metric": r["metric"],
                    "mean": r["mean"], "std": r["std"], "seeds": r["seeds"], "n": r["n"]})
        if r["metric"] != "recall_1m":
            continue
        mean, seeds = float(r["mean"]), int(r["seeds"])
        half = T95.get(seeds - 1, 2.0) * float(r["std"]) / seeds ** 0.5 if seeds > 1 else 0.0
        if r["set"] not in bands:
            fail(f"{src}: row '{r['method']}' has set '{r['set']}', not f or g")
        bands[r["set"]].append({"x": frac, "series": method.split(" (")[0], "mean": mean / 100,
                                "low": (mean - half) / 100, "high": (mean + half) / 100})
    files = [(f"{d}/label_efficiency.csv", out,
              ["fraction", "method", "set", "metric", "mean", "std", "seeds", "n"])]
    files += [(f"{d}/label_efficiency_bands_{s}.csv", b, ["x", "series", "mean", "low", "high"])
              for s, b in bands.items()]
    for path, data, fields in files:
        with open(path + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            w.writeheader()
            w.writerows(data)
        os.replace(path + ".tmp", path)
    points = sum(len(b) for b in bands.values())
    print(f"label_efficiency.py: {len(out)} rows, {points} band points -> {d}/label_efficiency.csv")


main()
