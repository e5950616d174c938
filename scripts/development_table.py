#!/usr/bin/env python3
"""Tabulates the development-set runs (protocol 1) under results/development/, one row per configuration folder.

The leaderboard lists protocol-1 runs as excluded (their configurations were chosen on the splits they report), so
this script is how docs/ddt-experiments.md's numbers are read back from their run files:

    python3 scripts/development_table.py                      # every folder, Markdown
    python3 scripts/development_table.py results/development/vpam/single-map/obstacles/coords

Each row: the folder, its seeds, and per split the success rate (mean over seeds, ± standard error where there are
several), then new_demo's episodes with an obstacle placed / without ("disturbed" / "undisturbed").
"""
import glob
import json
import math
import os
import sys


def mean_se(values):
    m = sum(values) / len(values)
    if len(values) < 2:
        return f"{m:.2f}"
    var = sum((v - m) ** 2 for v in values) / (len(values) - 1)
    return f"{m:.2f} ± {math.sqrt(var / len(values)):.2f}"


def split_cell(runs, split, condition="all"):
    vals = [r["metrics"][split][condition]["success_rate"] for r in runs
            if split in r["metrics"] and condition in r["metrics"][split]]
    return mean_se(vals) if len(vals) == len(runs) else "–"


def main(roots):
    folders = sorted({os.path.dirname(f) for root in roots
                      for f in glob.glob(os.path.join(root, "**", "seed_*.json"), recursive=True)})
    if not folders:
        sys.exit(f"development_table: no run files under {', '.join(roots)}")
    print("| folder (under results/development/) | seeds | seen | new_demo | new_map | new_demo with / without "
          "an obstacle |")
    print("|---|---|---|---|---|---|")
    for d in folders:
        runs = []
        for f in sorted(glob.glob(os.path.join(d, "seed_*.json"))):
            try:
                r = json.load(open(f))
            except (OSError, ValueError) as e:
                sys.exit(f"development_table: cannot read {f}: {e}")
            if r.get("kind") == "osil-bench-run" and r.get("status") == "ok":
                runs.append(r)
        if not runs:
            continue
        seeds = ", ".join(str(r["spec"]["seed"]) for r in runs)
        dist = split_cell(runs, "new_demo", "disturbed")
        undist = split_cell(runs, "new_demo", "undisturbed")
        name = os.path.relpath(d, "results/development") if d.startswith("results/development") else d
        print(f"| `{name}` | {seeds} | {split_cell(runs, 'seen')} | {split_cell(runs, 'new_demo')} | "
              f"{split_cell(runs, 'new_map')} | {dist} / {undist} |")


if __name__ == "__main__":
    main(sys.argv[1:] or ["results/development"])
