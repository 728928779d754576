#!/usr/bin/env python3
"""The equivalence table of docs/experiments.md: one batch against another, same scenarios.

Usage: tools/mode-table.py REFERENCE_DIR OTHER_DIR

Each DIR is a `coop batch` results folder (its records.jsonl), typically pixel mode and
projected mode on the same seeds. Per scenario: success (of the trials that ran), then every
metric's mean ± SD over the successful trials, Observer and ground truth, and whether the
difference of the means is within one seed-to-seed SD of the reference. Prints a Markdown
table and a last line counting the rows outside. Exits 1 if a folder has no records or the
two hold different scenarios.
"""
import json
import statistics
import sys

METRICS = [
    ("completion_time_s", "completion time (s)"),
    ("angular_displacement_deg", "AD (deg)"),
    ("cumulative_ad_deg", "cumulative AD (deg)"),
    ("final_distance_mm", "final distance (mm)"),
    ("path_efficiency", "PE"),
]


def load(folder):
    with open(f"{folder}/records.jsonl", encoding="utf-8") as f:
        records = [json.loads(line) for line in f if line.strip()]
    if not records:
        raise SystemExit(f"{folder}/records.jsonl: no records")
    by = {}
    for r in records:
        by.setdefault(r["scenario"], []).append(r)
    return by


def mean_sd(values):
    if not values:
        return float("nan"), float("nan")
    return statistics.mean(values), statistics.stdev(values) if len(values) > 1 else 0.0


def fmt(x):
    return f"{x:.4g}"


def rows(name, ref, other):
    out = []
    ran_r = [r for r in ref if r["outcome"] != "error"]
    ran_o = [r for r in other if r["outcome"] != "error"]
    ok_r = [r for r in ran_r if r["outcome"] == "success"]
    ok_o = [r for r in ran_o if r["outcome"] == "success"]
    out.append((name, "success", f"{len(ok_r)}/{len(ran_r)}", f"{len(ok_o)}/{len(ran_o)}",
                f"{len(ok_o) - len(ok_r):+d}", None))
    for source in ("observer", "truth"):
        for key, label in METRICS:
            a = [r[source][key] for r in ok_r if r[source].get(key) is not None]
            b = [r[source][key] for r in ok_o if r[source].get(key) is not None]
            ma, sa = mean_sd(a)
            mb, sb = mean_sd(b)
            within = abs(mb - ma) <= sa
            out.append((name, f"{label}, {source}", f"{fmt(ma)} ± {fmt(sa)}",
                        f"{fmt(mb)} ± {fmt(sb)}", f"{mb - ma:+.3g}", within))
    return out


def main(argv):
    if len(argv) != 3:
        raise SystemExit(__doc__)
    ref, other = load(argv[1]), load(argv[2])
    if sorted(ref) != sorted(other):
        raise SystemExit(f"different scenarios: {sorted(ref)} against {sorted(other)}")
    print("| exp | metric | reference mean ± SD (seed-to-seed) | other mean ± SD | difference "
          "| within one reference SD |")
    print("|---|---|---|---|---|---|")
    outside = 0
    for name in sorted(ref):
        for exp, metric, a, b, diff, within in rows(name, ref[name], other[name]):
            mark = "" if within is None else ("✓" if within else "✗")
            outside += within is False
            print(f"| {exp} | {metric} | {a} | {b} | {diff} | {mark} |")
    print(f"\n{outside} metric means outside one reference SD")


if __name__ == "__main__":
    main(sys.argv)
