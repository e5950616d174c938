#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Success per demo of one split, for one or more run files (the same dataset): which demos fail, and in which runs.

A split's success rate averages over its demos' episodes; with ~20 demos per split (VPAM single-map new_demo), one
demo that fails all of its episodes moves the rate by ~0.05. This prints, per demo, successes / episodes in each run,
and the demos that fail at least half their episodes in every run.

  python3 scripts/per_demo.py results/.../seed_0.json results/.../seed_1.json --split val_demo --condition undisturbed
"""
import argparse
import json
import sys


def per_demo(path, split, condition):
    try:
        with open(path) as f:
            e = json.load(f)["episodes"]
    except (OSError, ValueError, KeyError) as err:
        sys.exit(f"per_demo: {path}: not a run file with episodes ({err})")
    counts = {}
    for i, demo in enumerate(e["demo"]):
        if e["split"][i] != split:
            continue
        disturbed = e["disturbances"][i] > 0
        if condition == "disturbed" and not disturbed or condition == "undisturbed" and disturbed:
            continue
        ok, n = counts.get(demo, (0, 0))
        counts[demo] = (ok + e["success"][i], n + 1)
    return counts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run files (seed_k.json) of the same dataset")
    ap.add_argument("--split", default="val_demo")
    ap.add_argument("--condition", choices=["all", "disturbed", "undisturbed"], default="all")
    args = ap.parse_args()
    tables = [per_demo(p, args.split, args.condition) for p in args.runs]
    demos = sorted(set().union(*tables))
    if not demos:
        sys.exit(f"per_demo: no {args.split} episodes ({args.condition}) in these runs")
    print("demo  " + "  ".join(f"run{k:<2d}" for k in range(len(tables))))
    always = []
    for d in demos:
        cells = [t.get(d) for t in tables]
        print(f"{d:4d}  " + "  ".join(f"{c[0]:2d}/{c[1]:<2d}" if c else "  -  " for c in cells))
        if all(c and c[0] * 2 < c[1] for c in cells):
            always.append(d)
    for k, p in enumerate(args.runs):
        ok = sum(c[0] for c in tables[k].values())
        n = sum(c[1] for c in tables[k].values())
        print(f"run{k}: {ok}/{n} = {ok / n:.2f}  {p}")
    print(f"failing at least half their episodes in every run: {always if always else 'none'}")


if __name__ == "__main__":
    main()
