#!/usr/bin/env python3
"""What a campaign costs: per learner row of a plan file, the cells done, their measured training and evaluation
time (each run file's `timing`, one process on one core), and what the missing cells would cost at the done cells'
mean. A training resumed from a checkpoint records in `train_s` only its last process's wall time; its learner's own
time (updates, actor forwards, env steps), which the checkpoint carries across the restarts, counts instead where it
is the larger (work lost at a kill, redone after the last checkpoint, is not counted).
Usage: scripts/campaign_cost.py results/plans/vpam-leaderboard.plan.json [--md]"""
import json
import sys


def label(cell):
    name = cell["learner"] + ("+" + cell["variant"] if cell.get("variant") else "")
    return name + ("" if cell.get("budget", "quick") == "quick" else "@" + cell["budget"])


def training_seconds(timing):
    learner = timing.get("training") if isinstance(timing.get("training"), dict) else {}
    own = sum(learner.get(k) or 0.0 for k in ("update_s", "act_s", "env_s"))
    return max(timing["train_s"], own)


def cell_done(cell):
    """The cell's run file, if it exists and is this cell's (status ok, the plan's config hash and splits), else None."""
    try:
        with open(cell["path"]) as f:
            run = json.load(f)
    except (OSError, ValueError):  # missing, or a torn or foreign file: not this cell's result
        return None
    spec = run.get("spec", {})
    if run.get("status") != "ok" or spec.get("plan_config_hash", spec.get("learner_config_hash")) != cell[
            "learner_config_hash"] or spec.get("splits") != cell["splits"]:
        return None
    return run


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    md = "--md" in sys.argv
    if len(args) != 1:
        sys.exit(__doc__)
    with open(args[0]) as f:
        plan = json.load(f)
    rows = {}
    for cell in plan["cells"]:
        row = rows.setdefault(label(cell), {"planned": 0, "done": 0, "train_s": 0.0, "eval_s": 0.0, "cpus": set()})
        row["planned"] += 1
        run = cell_done(cell)
        if run is None:
            continue
        row["done"] += 1
        row["train_s"] += training_seconds(run["timing"])
        row["eval_s"] += run["timing"]["eval_s"]
        row["cpus"].add(run.get("provenance", {}).get("context", {}).get("cpu_model", "?"))
    header = ["row", "cells done / planned", "train h (done)", "eval h (done)", "h per cell", "h to finish (est.)"]
    table = []
    total_done = total_left = 0.0
    for name, r in rows.items():
        spent = (r["train_s"] + r["eval_s"]) / 3600
        per = spent / r["done"] if r["done"] else float("nan")
        left = per * (r["planned"] - r["done"]) if r["done"] else float("nan")
        total_done += spent
        total_left += 0 if left != left else left
        table.append([name, f"{r['done']} / {r['planned']}", f"{r['train_s'] / 3600:.2f}", f"{r['eval_s'] / 3600:.2f}",
                      "–" if per != per else f"{per:.2f}", "–" if left != left else f"{left:.1f}"])
    table.append(["all", f"{sum(r['done'] for r in rows.values())} / {sum(r['planned'] for r in rows.values())}",
                  "", "", "", f"{total_left:.1f} (rows with a done cell)"])
    if md:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for t in table:
            print("| " + " | ".join(t) + " |")
    else:
        widths = [max(len(str(x[i])) for x in [header] + table) for i in range(len(header))]
        for t in [header] + table:
            print("  ".join(str(x).ljust(w) for x, w in zip(t, widths)))
    print(f"\ncore-hours spent on done cells: {total_done:.1f}; CPUs: "
          f"{', '.join(sorted(set().union(*[r['cpus'] for r in rows.values()])))}")


if __name__ == "__main__":
    main()
