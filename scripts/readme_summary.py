#!/usr/bin/env python3
"""The README's results summary, generated from the bench's committed tables.

Reads docs/results/<preset>/table1.csv and comparisons.csv (written by `floc tables`, copied by
scripts/update_readme_results.sh) and prints a Markdown block: the main rows of Table 1 at R@1 m
(mean +- std over seeds, n frames and floors), the headline comparisons with their verdicts,
which follow from each interval (above 0: supported, below: contradicted, else not resolved),
the room prior's comparisons (every table, against the same weights without the prior), and the
answer to the paper's title question at each trunk depth and fraction of the training floors: the
room-type control, Ours and scratch compared (Table 1, table1_deep and label_fractions), in at
most 15 lines whatever the number of settings.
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
DEPTHS = [("table1", "layer2 (20 columns), all", "F3Loc_s", "Ours_s", ""),
          ("table1_deep", "layer4 (10 columns), all", "F3Loc_s (trunk to layer4)",
           "Ours_s (trunk to layer4)", "")]
# And at trunk depth 4 on a part of the training floors (the label_fractions table).
for _frac in ("1/8", "1/4", "1/2"):
    _s = f", {_frac} of the training floors"
    DEPTHS.append(("label_fractions", f"layer4, {_frac}",
                   "F3Loc_s (trunk to layer4)" + _s, "Ours_s (trunk to layer4)" + _s, _s))
CONTROL = "Room-type supervised_s"


def fmt_diff(r):
    lo, hi = float(r["ci_low"]), float(r["ci_high"])
    return f"{float(r['diff_mean']):+.1f} [{lo:+.1f}, {hi:+.1f}]"


def title_question(d, comp):
    """The 'Can room style knowledge help?' block: one table row per trunk depth and fraction of the
    training floors (R@1 m on both sets; comparisons.csv has R@0.5 m too) and generated sentences
    that group the settings by what the control shows. Kept short: the README's block is at most
    15 lines whatever the number of settings."""
    rows_out = []
    groups = {"seen": [], "below": [], "open": []}
    shares = []
    cache = {}

    def table_rows(name):
        """A table's CSV rows, read once (None when the table was not written)."""
        if name not in cache:
            cache[name] = read_optional(f"{d}/{name}.csv")
        return cache[name]

    for table, depth, scratch, ours, suffix in DEPTHS:
        rows = table_rows(table)
        if rows is None:
            continue
        control = next((r["method"] for r in rows
                        if r["method"].startswith(CONTROL) and r["method"].endswith(suffix)), None)
        if control is None:
            continue

        def seeds(m):
            hit = [r for r in rows if r["method"] == m and r["metric"] == "recall_1m"]
            return hit[0]["seeds"] if hit else "0"

        def find(a, b, s, metric="recall_1m"):
            hit = [r for r in comp if r["table"] == table and r["set"] == s and r["metric"] == metric
                   and r["method_a"] == a and r["method_b"] == b]
            return hit[0] if hit else None

        def mean(m, s="f"):
            hit = [r for r in rows if r["method"] == m and r["set"] == s and r["metric"] == "recall_1m"]
            return float(hit[0]["mean"]) if hit else None

        gains = {s: find(control, scratch, s) for s in ("f", "g")}
        if not any(gains.values()):
            continue  # not run at this depth or fraction yet: no row, no sentence
        cells = []
        for a, b in ((control, scratch), (ours, scratch), (ours, control)):
            # With one seed on a side the interval leaves out training noise: a resolved verdict
            # says so.
            one_seed = "1" in (seeds(a), seeds(b))
            for s in ("f", "g"):
                r = find(a, b, s)
                if not r:
                    cells.append("not run")
                    continue
                v = verdict(float(r["ci_low"]), float(r["ci_high"]))
                mark = "" if v == "not resolved" else f" **{v}{' at one seed' if one_seed else ''}**"
                cells.append(fmt_diff(r) + mark)
        # The headroom: scratch against the oracle at the same column count (R@1 m, synth_f).
        # The label fractions share table1_deep's test sets and column count, hence its oracle.
        oracle_rows = (rows if table != "label_fractions" else table_rows("table1_deep")) or []
        oracle = next((float(r["mean"]) for r in oracle_rows if r["method"].startswith("Oracle at")
                       and "room prior" not in r["method"] and "F3Loc_m" not in r["method"]
                       and r["set"] == "f" and r["metric"] == "recall_1m"), None)
        base = f"{mean(scratch):.1f}" if mean(scratch) is not None else "-"
        if oracle is not None:
            base += f" / {oracle:.1f}"
        rows_out.append(f"| {depth} | {seeds(scratch)} / {seeds(control)} / {seeds(ours)} | {base} | "
                        + " | ".join(cells) + " |")
        seen = [s for s, r in gains.items() if r and float(r["ci_low"]) > 0]
        below = [s for s, r in gains.items() if r and float(r["ci_high"]) < 0]
        # A setting whose scratch or control has fewer seeds than the table's fullest row says so
        # in the sentences, so that a verdict at one seed is not read as one at all of them.
        full = max(int(r["seeds"]) for r in rows if r["metric"] == "recall_1m")
        have = min(int(seeds(scratch)), int(seeds(control)))
        label = depth if have >= full else f"{depth} ({have} of {full} seeds so far)"
        if seen:
            groups["seen"].append(label)
            for s in seen:
                o = find(ours, scratch, s)
                if o:
                    shares.append(f"{label}, synth_{s}: "
                                  f"{100 * float(o['diff_mean']) / float(gains[s]['diff_mean']):.0f} %")
        elif below:
            groups["below"].append(label)
        else:
            groups["open"].append(label)
    if not rows_out:
        return
    sentences = []
    if groups["seen"]:
        sentences.append("The control gains over scratch (R@1 m, interval above 0 on a set) at: "
                         + "; ".join(groups["seen"]) + ". Ours' share of that gain: "
                         + ("; ".join(shares) if shares else "Ours not run") + ".")
    if groups["below"]:
        sentences.append("The control is below scratch (and above it on neither set) at: "
                         + "; ".join(groups["below"]) + ".")
    if groups["open"]:
        sentences.append("Control − scratch is not resolved on either set at: "
                         + "; ".join(groups["open"]) + ": there this bench does not register room "
                         "knowledge in the encoder, so Ours' share of it is undefined.")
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
    print()
    print("**Can room style knowledge help?** The room-type supervised pre-training (it uses room "
          "labels) is the positive control: what room knowledge in the encoder can give on this "
          "bench. R@1 m, A − B in points with its 95 % interval over test floors and seeds "
          "(R@0.5 m: comparisons.csv); an interval that excludes 0 is marked.")
    print()
    print("| trunk, training floors | seeds scratch / control / Ours | scratch / oracle, synth_f (%) "
          "| control − scratch, synth_f | synth_g | Ours − scratch, synth_f | synth_g "
          "| Ours − control, synth_f | synth_g |")
    print("|---|---|---|---|---|---|---|---|---|")
    for line in rows_out:
        print(line)
    print()
    for sentence in sentences:
        print(sentence)


def read_optional(path):
    """A CSV's rows, or None when the file does not exist (a table or sweep not run yet)."""
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        return None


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
    rows = read_optional(sweep) or []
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
