#!/usr/bin/env python3
"""The paper's Table 10 (its complex-planning columns) beside osil-bench's manipulation leaderboard
(docs/results-manipulation.md). Reads a leaderboard JSON (`osil-bench leaderboard results/manipulation --format
json`) on stdin or from a file and prints a Markdown table of seen / new_demo success (mean over seeds) for grasp,
stack and collect, one for the multi-task setting (the paper reports it in pictures only, Figs. 36-38), and one per
`shift=` override (the objects moved after the demo; not in the paper). With `--runs DIR` (the results folder), also
the multi-task learner's success on each task's demos, from the episodes' `world` column of its run files (files
without the column are left out and named on stderr).
The paper's rows are 3 seeds on its own, unpublished environment and demos."""
import glob
import json
import os
import sys

from table_mujoco import table

TASKS = ["grasp", "stack", "collect"]
# Table 10, complex manipulation: learner -> per task (seen, unseen).
TABLE10 = {"ddt": [(0.98, 0.84), (0.77, 0.84), (0.99, 0.61)], "dcrl": [(0.30, 0.70), (0.00, 0.00), (0.00, 0.00)],
           "trans4osil": [(0.28, 0.20), (0.00, 0.02), (0.17, 0.06)], "cbmrl": [(0.71, 0.49), (0.00, 0.00), (0.00, 0.00)]}


def per_task(root):
    """(task, override, learner label) -> (seen, new_demo, seeds): the multi-task runs' success on each task's demos,
    mean over seeds of each seed's rate."""
    rates = {}  # (task, override, label) -> {split: [rate per seed]}
    for path in sorted(glob.glob(os.path.join(root, "manipulation", "multi-task*", "*", "seed_*.json"))):
        run = json.load(open(path))
        eps = run["episodes"]
        if "world" not in eps:
            print(f"table_manipulation: {path} has no episode worlds (written before the column); left out",
                  file=sys.stderr)
            continue
        # The dataset's expert names the tasks in world order ("manip-primitives-grasp+...").
        tasks = [e.split("manip-primitives-", 1)[-1] for e in run["dataset"]["expert"].split("+")]
        if sorted(tasks) != sorted(TASKS):
            raise SystemExit(f"table_manipulation: {path}: cannot read the tasks from expert "
                             f"'{run['dataset']['expert']}'")
        override = run["spec"]["setting"].partition(":")[2]
        label = os.path.basename(os.path.dirname(path))
        tally = {}
        for split, world, success in zip(eps["split"], eps["world"], eps["success"]):
            if split in ("seen", "new_demo"):
                t = tally.setdefault((tasks[world], split), [0, 0])
                t[0] += success
                t[1] += 1
        for (task, split), (won, n) in tally.items():
            rates.setdefault((task, override, label), {}).setdefault(split, []).append(won / n)
    mean = lambda xs: sum(xs) / len(xs)
    return {k: (mean(v["seen"]), mean(v["new_demo"]), min(len(v["seen"]), len(v["new_demo"])))
            for k, v in rates.items() if "seen" in v and "new_demo" in v}


def main():
    args = sys.argv[1:]
    runs = None
    if len(args) >= 2 and args[0] == "--runs":
        runs, args = args[1], args[2:]
    board = json.load(open(args[0]) if args else sys.stdin)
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
    tasks_of_multi = per_task(runs) if runs else {}
    for override in sorted({m for (_, m, _) in tasks_of_multi}):
        what = f", with `{override}`" if override else ""
        print(f"\n**Multi-task, per task{what}** (the multi-task learner on each task's demos; seen / new_demo)\n")
        print(table(tasks_of_multi, TASKS, override, {}, True).replace("mean (Table 1)", "mean"))
    for shift in sorted({m for (_, m, _) in ours if m}):
        print(f"\n**With `{shift}`**: every object moved by one offset after the demo (not in the paper; seen / "
              "new_demo)\n")
        print(table(ours, TASKS + ["multi-task"], shift, {}, False))


if __name__ == "__main__":
    main()
