#!/usr/bin/env python3
"""Compares two campaign folders that ran the same plan (an uninterrupted one and a killed, sharded or remote one):
every run file, learning curve and the leaderboard must be equal, field for field, except what is wall-clock
(timing, generation times) and the folders' own paths. Usage: compare_campaigns.py NAME DIR_A DIR_B (NAME prefixes
the messages). Exit 1 on any difference."""
import json
import os
import sys

name, a_root, b_root = sys.argv[1:4]
WALL_CLOCK = {"timing", "generated_at", "generated", "wall_s", "act_s", "env_s", "update_s", "train_s", "eval_s"}


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in WALL_CLOCK}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def load(path):
    if path.endswith(".jsonl"):
        return [strip(json.loads(line)) for line in open(path) if line.strip()]
    return strip(json.load(open(path)))


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            rel = os.path.relpath(os.path.join(d, n), root)
            if (n.startswith("seed_") and (n.endswith(".json") or n.endswith(".curve.jsonl"))
                    and ".ckpt" not in rel and ".model" not in rel) or n == "leaderboard.json":
                out.add(rel)
    return out


fa, fb = files(a_root), files(b_root)
problems = [f"only in {a_root}: {f}" for f in sorted(fa - fb)]
problems += [f"only in {b_root}: {f}" for f in sorted(fb - fa)]
for f in sorted(fa & fb):
    x, y = load(os.path.join(a_root, f)), load(os.path.join(b_root, f))
    # Paths name the campaign's own folder.
    x, y = json.loads(json.dumps(x).replace(a_root, "ROOT")), json.loads(json.dumps(y).replace(b_root, "ROOT"))
    if x != y:
        problems.append(f"differs: {f}")
for p in problems:
    print(f"{name}:", p, file=sys.stderr)
print(f"{name}: {len(fa & fb)} files compared, {len(problems)} problem(s)", file=sys.stderr)
sys.exit(1 if problems else 0)
