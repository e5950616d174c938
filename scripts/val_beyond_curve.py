#!/usr/bin/env python3
"""Success on the val_demo demos a learning curve did not see.

DDT's learning curve scores the first `eval_demos` (20) demos of the val_demo split, in split order; a stopping point
chosen on that curve (keep=best-val) is optimistic on them. This prints, per run file, the val_demo success rate on
all demos and on the demos after the first N, the held-out part that can judge such a choice.

Usage: scripts/val_beyond_curve.py [--curve-demos N] RUN_FILE...
"""
import argparse
import json
import sys


def rates(path, curve_demos):
    with open(path) as f:
        run = json.load(f)
    ep = run["episodes"]
    rows = [i for i, s in enumerate(ep["split"]) if s == "val_demo"]
    if not rows:
        raise ValueError(f"{path}: no val_demo episodes")
    order = []  # demos in the order the split lists them (evaluation runs them in that order)
    for i in rows:
        if ep["demo"][i] not in order:
            order.append(ep["demo"][i])
    seen_by_curve = set(order[:curve_demos])
    held = [i for i in rows if ep["demo"][i] not in seen_by_curve]
    ok = lambda idx: sum(1 for i in idx if ep["success"][i]) / len(idx) if idx else float("nan")
    return len(order), ok(rows), len(order) - len(seen_by_curve), len(held), ok(held)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--curve-demos", type=int, default=20)
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    lines = []
    for path in a.runs:
        try:
            n, all_rate, n_held, n_ep, held_rate = rates(path, a.curve_demos)
        except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
            print(f"val_beyond_curve: {path}: {e}", file=sys.stderr)
            return 1
        lines.append(f"| {path} | {all_rate:.2f} ({n} demos) | {n_held} | {n_ep} | {held_rate:.2f} |")
    print("| run file | val_demo, all demos | demos after the curve's | their episodes | success |")
    print("|---|---|---|---|---|")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
