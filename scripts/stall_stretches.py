#!/usr/bin/env python3
"""How long do a DDT policy's episodes go without progress along the demo? The stall signal of `stall_end=N`.

Usage: scripts/stall_stretches.py RUN_FILE CRITICS_DIR [--split val_demo] [--patience 5 10 15 20 30] [--option k=v]

RUN_FILE is a run's seed_<k>.json (VPAM); CRITICS_DIR a training checkpoint (seed_<k>.ckpt, or a committed
seed_<k>.critics), which `osil-bench render --q-probe` needs for its per-step CSV (its nearest_demo_step column is
the OSIL reward's i*). Every episode of the split is re-rendered with the deterministic policy (pass the run's
--learner-options through --option) and its outcome checked against the run file. Printed: for each patience N,
how many episodes of each outcome have N steps in a row without a demo step further than the furthest before (the
rule of ddt/stall.h); the longest such stretch of the successes; and the time-outs by how far they still move,
the largest distance of their last 30 positions from the mean of those positions (world units). Run from the
repository root after building.
"""
import argparse
import collections
import json
import math

from rollout_csv import rollout_rows


def longest_stretch(nearest):
    """The most steps in a row that did not pass the furthest demo step reached before them."""
    furthest, since, longest = -1, 0, 0
    for n in nearest:
        if n > furthest:
            furthest, since = n, 0
        else:
            since += 1
            longest = max(longest, since)
    return longest


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_file")
    ap.add_argument("critics_dir")
    ap.add_argument("--split", default="val_demo")
    ap.add_argument("--patience", type=int, nargs="+", default=[5, 10, 15, 20, 30])
    ap.add_argument("--option", action="append", default=[], help="--learner-option for the render")
    a = ap.parse_args()
    run = json.load(open(a.run_file))
    e = run["episodes"]
    picked = [i for i in range(len(e["demo"])) if e["split"][i] == a.split]
    episodes = []  # (outcome, longest stretch, spread of the last 30 positions)
    for i in picked:
        rows = rollout_rows(run, i, a.critics_dir, a.option)
        outcome = "success" if e["success"][i] else "death" if e["death"][i] else "timeout"
        xy = [(float(r["x"]), float(r["y"])) for r in rows[-30:]]
        cx, cy = sum(p[0] for p in xy) / len(xy), sum(p[1] for p in xy) / len(xy)
        spread = max(math.hypot(p[0] - cx, p[1] - cy) for p in xy)
        episodes.append((outcome, longest_stretch([int(r["nearest_demo_step"]) for r in rows]), spread))
    counts = collections.Counter(o for o, _, _ in episodes)
    print(f"{a.split}: {len(episodes)} episodes, {dict(counts)}")
    for n in a.patience:
        stalled = collections.Counter(o for o, s, _ in episodes if s >= n)
        print(f"  patience {n:3d}: stalled " + ", ".join(f"{o} {stalled[o]} of {counts[o]}" for o in sorted(counts)))
    print("  successes' longest stretch: " +
          str(sorted(collections.Counter(s for o, s, _ in episodes if o == "success").items())))
    spread = collections.Counter("< 0.05" if d < 0.05 else "< 0.5" if d < 0.5 else ">= 0.5"
                                 for o, _, d in episodes if o == "timeout")
    print(f"  time-outs by the spread of their last 30 positions [world units]: {dict(spread)}")


if __name__ == "__main__":
    main()
