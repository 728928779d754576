#!/usr/bin/env python3
"""One table row per batch folder for docs/future-work.md, "N robots with a vote".

Usage: tools/vote-table.py LABEL=DIR [LABEL=DIR ...]

Each DIR is a `coop batch` results folder (its records.jsonl). A row gives the label, success
(of the trials that ran), completion time (mean ± SD and median) and cumulative angular
displacement (Observer metrics, over the successful trials), and pushes per robot (the record's `pushes`,
written with behavior.push_vote_k > 0, divided by the robot count given in the label as nN;
mean over all trials). Exits 1 if a folder has no records.
"""
import json
import re
import statistics
import sys


def mean_sd(values):
    if not values:
        return "–"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.mean(values):.1f} ± {sd:.1f}"


def row(label, folder):
    with open(f"{folder}/records.jsonl", encoding="utf-8") as f:
        records = [json.loads(line) for line in f if line.strip()]
    if not records:
        raise SystemExit(f"{folder}/records.jsonl: no records")
    ran = [r for r in records if r["outcome"] != "error"]
    ok = [r for r in ran if r["outcome"] == "success"]
    times = [r["observer"]["completion_time_s"] for r in ok]
    cad = [r["observer"]["cumulative_ad_deg"] for r in ok]
    n = re.search(r"n(\d+)", label)
    robots = int(n.group(1)) if n else 2
    pushes = [r["pushes"] / robots for r in ran if "pushes" in r]
    per_robot = f"{statistics.mean(pushes):.1f}" if pushes else "–"
    median = f"{statistics.median(times):.1f}" if times else "–"
    return (f"| {label} | {len(ok)}/{len(ran)} | {mean_sd(times)} | {median} | {mean_sd(cad)} "
            f"| {per_robot} |")


def main(argv):
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    print("| arm | success | time (s) | median time (s) | CAD (°) | pushes per robot |")
    print("|---|---|---|---|---|---|")
    for arg in argv[1:]:
        label, folder = arg.split("=", 1)
        print(row(label, folder))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
