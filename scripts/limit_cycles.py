#!/usr/bin/env python3
"""Are a DDT policy's time-outs limit cycles? Re-renders a run's disturbed time-outs and checks their ends.

Usage: scripts/limit_cycles.py RUN_FILE CRITICS_DIR [--episodes N] [--split seen] [--tolerance 1e-3]

RUN_FILE is a run's seed_<k>.json (VPAM); CRITICS_DIR a training checkpoint (seed_<k>.ckpt, or a committed
seed_<k>.critics), which `osil-bench render --q-probe` needs for its per-step CSV. For the first N disturbed (--condition undisturbed: obstacle-free)
time-outs of the split it prints the smallest period p <= 60 steps with which the last p positions repeat the p
before them (to the tolerance, world units), the radius of the last 40 positions around their mean, and the
nearest demo steps there; for the periodic ones, the mean over the last period of the authors' per-step OSIL reward
(reward=authors, the preset's: (1 - min(d + exp(-d) |a - a_bar|, 2)) / 10, from the CSV's distance to the nearest
demo state and the demo action there; no bonus) and what repeating it forever is worth, r / (1 - gamma), beside the
critic's Q of the policy's move along the cycle and how much the best of the 32 probe moves beats it. Then how many were periodic. The deterministic policy (the default evaluation) is
re-rendered; pass --learner-option through --option for others. Run from the repository root after building.
"""
import argparse
import json
import math

from rollout_csv import rollout_rows


def period_of(xy, tol, longest=60):
    for p in range(1, longest + 1):
        if 2 * p > len(xy):
            break
        if all(abs(xy[-1 - k][0] - xy[-1 - k - p][0]) < tol and abs(xy[-1 - k][1] - xy[-1 - k - p][1]) < tol
               for k in range(p)):
            return p
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_file")
    ap.add_argument("critics_dir")
    ap.add_argument("--episodes", type=int, default=25)
    ap.add_argument("--split", default="seen")
    ap.add_argument("--tolerance", type=float, default=1e-3)
    ap.add_argument("--option", action="append", default=[], help="--learner-option for the render")
    ap.add_argument("--gamma", type=float, default=0.99)
    ap.add_argument("--condition", choices=["disturbed", "undisturbed"], default="disturbed",
                    help="time-outs of episodes with an obstacle placed (default) or without")
    a = ap.parse_args()
    run = json.load(open(a.run_file))
    e = run["episodes"]
    picked = [i for i in range(len(e["demo"]))
              if e["split"][i] == a.split and e["timeout"][i]
              and (e["disturbances"][i] > 0) == (a.condition == "disturbed")][: a.episodes]
    periodic = 0
    for i in picked:
        rows = rollout_rows(run, i, a.critics_dir, a.option)
        xy = [(float(r["x"]), float(r["y"])) for r in rows]
        tail = xy[-40:]
        cx, cy = sum(p[0] for p in tail) / len(tail), sum(p[1] for p in tail) / len(tail)
        radius = max(math.hypot(p[0] - cx, p[1] - cy) for p in tail)
        near = [int(r["nearest_demo_step"]) for r in rows[-40:]]
        p = period_of(xy, a.tolerance)
        periodic += p is not None
        line = (f"demo {e['demo'][i]:3d} episode {e['episode'][i]}  period {p}  radius of the last 40 steps "
                f"{radius:.2f}  nearest demo steps {min(near)}..{max(near)}")
        if p is not None and "nearest_demo_dist [world units]" in rows[0]:
            cycle = rows[-p:]
            rewards, qs, gaps = [], [], []
            for r in cycle:
                d = float(r["nearest_demo_dist [world units]"])
                da = math.hypot(float(r["policy_dx"]) - float(r["demo_dx"]), float(r["policy_dy"]) - float(r["demo_dy"]))
                rewards.append((1 - min(d + math.exp(-d) * da, 2.0)) / 10)
                qs.append(float(r["q_policy"]))
                gaps.append(float(r["q_best"]) - float(r["q_policy"]))
            rbar = sum(rewards) / p
            line += (f"  cycle reward {rbar:+.3f}/step (forever: {rbar / (1 - a.gamma):+.2f})  Q(policy) "
                     f"{min(qs):.2f}..{max(qs):.2f}  best probe move above it by {min(gaps):.2f}..{max(gaps):.2f}")
        print(line)
    print(f"periodic: {periodic} of {len(picked)} {a.condition} time-outs")


if __name__ == "__main__":
    main()
