#!/usr/bin/env python3
"""What a DDT critic believes along evaluated episodes, summarised over many of them.

Usage: scripts/q_probe_stats.py RUN_FILE CRITICS_DIR [--episodes N] [--split seen] [--option k=v]

RUN_FILE is a run's seed_<k>.json (VPAM); CRITICS_DIR a training checkpoint (seed_<k>.ckpt, or a committed
seed_<k>.critics with its state.json, actor.pt and critics.pt). Re-renders N sampled disturbed time-outs and N
undisturbed successes of the split with `osil-bench render --q-probe` and prints, per group, the median over
episodes of the mean Q of the policy's move (time-outs: over their last 50 steps, where the agent is stalled) and of
the spread of Q between the policy's move, standing still and the best probe move. Run from the repository root
after building (build/osil-bench).
"""
import argparse
import json
import random

from rollout_csv import rollout_rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_file")
    ap.add_argument("critics_dir")
    ap.add_argument("--episodes", type=int, default=15)
    ap.add_argument("--split", default="seen")
    ap.add_argument("--option", action="append", default=[], help="the run's --learner-options, for the render")
    a = ap.parse_args()
    run = json.load(open(a.run_file))
    e = run["episodes"]
    n = len(e["demo"])
    idx = [i for i in range(n) if e["split"][i] == a.split]
    groups = {
        "disturbed time-outs": [i for i in idx if e["disturbances"][i] > 0 and e["timeout"][i]],
        "undisturbed successes": [i for i in idx if e["disturbances"][i] == 0 and e["success"][i]],
    }
    rng = random.Random(0)
    for name, pool in groups.items():
        q_means, spreads = [], []
        for i in rng.sample(pool, min(a.episodes, len(pool))):
            rows = rollout_rows(run, i, a.critics_dir, a.option)
            seg = rows[50:] if name == "disturbed time-outs" else rows
            q_means.append(sum(float(r["q_policy"]) for r in seg) / len(seg))
            spreads.append(sum(max(float(r["q_best"]), float(r["q_policy"]), float(r["q_stay"])) -
                               min(float(r["q_policy"]), float(r["q_stay"])) for r in seg) / len(seg))
        q_means.sort()
        spreads.sort()
        print("%-22s n=%2d  Q(policy) median %.2f [%.2f, %.2f]  action spread median %.2f" %
              (name, len(q_means), q_means[len(q_means) // 2], q_means[0], q_means[-1], spreads[len(spreads) // 2]))


if __name__ == "__main__":
    main()
