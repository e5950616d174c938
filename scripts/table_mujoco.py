#!/usr/bin/env python3
"""The paper's MuJoCo tables beside osil-bench's leaderboard (docs/results-mujoco.md). Reads a leaderboard JSON
(`osil-bench leaderboard results/gymnasium results/metaworld --format json`) on stdin or from a file and prints
Markdown tables, seen / new_demo success (mean over seeds): the Meta-World-like tasks without and with disturbance
beside the paper's Table 9 (its row means are Table 1's), and Reacher and Pusher beside Table 10 (the paper has no
disturbance there). osil-bench's rows are marked with their seed counts; the paper's are 3 seeds, 20M env steps, its
own Meta-World and demos."""
import json
import sys

from table8 import ORDER, rank  # the leaderboard's learner order, shared with the VPAM table

METAWORLD = ["shelf-place", "peg-insert-side", "pick-place-hole", "sweep"]
GYM = ["reacher", "pusher"]
# Table 9: (no disturbance, disturbance) -> learner -> per task (seen, new_demo).
TABLE9 = {
    "no-disturbance": {
        "ddt": [(1.00, 0.94), (1.00, 0.62), (1.00, 0.84), (1.00, 1.00)],
        "dcrl": [(0.97, 0.76), (1.00, 0.28), (0.00, 0.00), (0.95, 0.44)],
        "trans4osil": [(0.02, 0.04), (0.04, 0.08), (0.00, 0.00), (0.50, 0.32)],
        "cbmrl": [(0.78, 0.44), (0.84, 0.16), (0.16, 0.00), (1.00, 0.94)],
    },
    "disturbance": {
        "ddt": [(0.79, 0.44), (0.92, 0.70), (1.00, 0.90), (0.61, 0.40)],
        "dcrl": [(0.75, 0.34), (0.07, 0.02), (0.00, 0.00), (0.10, 0.10)],
        "trans4osil": [(0.00, 0.00), (0.00, 0.00), (0.00, 0.00), (0.00, 0.00)],
        "cbmrl": [(0.18, 0.14), (0.02, 0.14), (0.00, 0.00), (0.12, 0.10)],
    },
}
TABLE10 = {"ddt": [(0.98, 0.95), (0.96, 0.94)], "dcrl": [(0.65, 0.50), (0.89, 0.87)],
           "trans4osil": [(0.63, 0.59), (0.20, 0.08)], "cbmrl": [(0.90, 0.87), (0.91, 0.85)]}
def pair(p):
    return "–" if p is None else f"{p[0]:.2f} / {p[1]:.2f}"


def mean_pair(pairs):
    if not pairs or any(p is None for p in pairs):
        return None
    return (sum(p[0] for p in pairs) / len(pairs), sum(p[1] for p in pairs) / len(pairs))


def table(ours, tasks, mode, paper, with_mean):
    head = "| learner | " + " | ".join(tasks) + (" | mean (Table 1) |" if with_mean else " |")
    lines = [head, "|---" * (len(tasks) + 1 + with_mean) + "|"]
    labels = sorted({l for (t, m, l) in ours if t in tasks and m == mode}, key=rank)
    for label in labels:
        cells = [ours.get((t, mode, label)) for t in tasks]
        seeds = sorted({c[2] for c in cells if c})
        row = [pair(c[:2] if c else None) for c in cells]
        if with_mean:
            row.append(pair(mean_pair([c[:2] if c else None for c in cells])))
        n = "/".join(str(s) for s in seeds)
        lines.append(f"| {label} (ours, {n} seed{'' if seeds == [1] else 's'}) | " + " | ".join(row) + " |")
    for learner in ORDER[:4]:
        if learner not in paper:
            continue
        row = [pair(p) for p in paper[learner]]
        if with_mean:
            row.append(pair(mean_pair(paper[learner])))
        lines.append(f"| {learner} (paper) | " + " | ".join(row) + " |")
    return "\n".join(lines)


def main():
    board = json.load(open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin)
    ours = {}  # (task, mode, label) -> (seen, new_demo, n_seeds)
    parts = {}
    for e in board["entries"]:
        if e["suite"] not in ("gymnasium", "metaworld") or e["condition"] != "all":
            continue
        if e["split"] not in ("seen", "new_demo") or ":" in e["setting"]:
            continue
        task, mode = e["setting"].split("/")
        parts.setdefault((task, mode, e["learner"]), {})[e["split"]] = (e["success"]["mean"], e["n_seeds"])
    for key, p in parts.items():
        if "seen" in p and "new_demo" in p:
            ours[key] = (p["seen"][0], p["new_demo"][0], min(p["seen"][1], p["new_demo"][1]))
    print("**Meta-World-like tasks without disturbance** (seen / new_demo)\n")
    print(table(ours, METAWORLD, "no-disturbance", TABLE9["no-disturbance"], True))
    print("\n**Meta-World-like tasks with disturbance** (seen / new_demo)\n")
    print(table(ours, METAWORLD, "disturbance", TABLE9["disturbance"], True))
    print("\n**Reacher and Pusher without disturbance** (seen / new_demo; Table 10)\n")
    print(table(ours, GYM, "no-disturbance", TABLE10, False))
    print("\n**Reacher and Pusher with the arm push** (seen / new_demo; not in the paper)\n")
    print(table(ours, GYM, "disturbance", {}, False))


if __name__ == "__main__":
    main()
