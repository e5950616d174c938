#!/usr/bin/env python3
"""The paper's Table 10 (its complex-planning columns) beside osil-bench's manipulation leaderboard
(docs/results-manipulation.md). Reads a leaderboard JSON (`osil-bench leaderboard results/manipulation --format
json`) on stdin or from a file and prints a Markdown table of seen / new_demo success (mean over seeds) for grasp,
stack and collect, one for the multi-task setting (the paper reports it in pictures only, Figs. 36-38), and one per
`shift=` override (the objects moved after the demo; not in the paper).
The paper's rows are 3 seeds on its own, unpublished environment and demos."""
import json
import sys

from table_mujoco import table

TASKS = ["grasp", "stack", "collect"]
# Table 10, complex manipulation: learner -> per task (seen, unseen).
TABLE10 = {"ddt": [(0.98, 0.84), (0.77, 0.84), (0.99, 0.61)], "dcrl": [(0.30, 0.70), (0.00, 0.00), (0.00, 0.00)],
           "trans4osil": [(0.28, 0.20), (0.00, 0.02), (0.17, 0.06)], "cbmrl": [(0.71, 0.49), (0.00, 0.00), (0.00, 0.00)]}


def main():
    board = json.load(open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin)
    parts = {}
    for e in board["entries"]:
        if e["suite"] != "manipulation" or e["split"] not in ("seen", "new_demo") or e["condition"] != "all":
            continue
        task, _, override = e["setting"].partition(":")
        if override and not override.startswith("shift="):
            continue
        parts.setdefault((task, override, e["learner"]), {})[e["split"]] = (e["success"]["mean"], e["n_seeds"])
    ours = {k: (p["seen"][0], p["new_demo"][0], min(p["seen"][1], p["new_demo"][1]))
            for k, p in parts.items() if "seen" in p and "new_demo" in p}
    print("**Grasp, stack and collect** (seen / new_demo; the paper's Table 10: seen / unseen)\n")
    print(table(ours, TASKS, "", TABLE10, True).replace("mean (Table 1)", "mean (Table 2)"))
    multi = {(t, "", l): v for (s, m, l), v in ours.items() if s == "multi-task" and not m for t in ["all three"]}
    if multi:
        print("\n**Multi-task** (one learner, 20 seen demos per task; seen / new_demo over the three tasks)\n")
        print(table(multi, ["all three"], "", {}, False))
    for shift in sorted({m for (_, m, _) in ours if m}):
        print(f"\n**With `{shift}`**: every object moved by one offset after the demo (not in the paper; seen / "
              "new_demo)\n")
        print(table(ours, TASKS + ["multi-task"], shift, {}, False))


if __name__ == "__main__":
    main()
