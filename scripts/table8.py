#!/usr/bin/env python3
"""The paper's Table 8 beside osil-bench's leaderboard, row by row (docs/results-vpam.md). Reads a leaderboard JSON
(`osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format json`) on stdin or from a file and prints a Markdown table:
per setting and learner, the paper's seen / new_demo / new_map and osil-bench's (mean over seeds, n seeds), with the
budget of each row. The paper's numbers are Table 8 as decoded in the reference notes (3 seeds, 20M env steps).
--row PAPER=LABEL puts the paper's row of a learner beside the leaderboard row that is that learner's configuration
(e.g. --row ddt=ddt+obstacles-bc); --row SUFFIX:PAPER=LABEL does so on the settings whose name ends with SUFFIX only,
and wins there over an unscoped --row (e.g. --row /no-coords:ddt=ddt)."""
import json
import sys

# Table 8: setting -> learner -> (seen, new_demo, new_map); None where the paper has no such split.
PAPER = {
    "single-map/no-obstacles/coords": {"ddt": (1.00, 0.94, None), "dcrl": (0.99, 0.93, None),
                                       "trans4osil": (0.43, 0.16, None), "cbmrl": (0.98, 0.76, None)},
    "single-map/obstacles/coords": {"ddt": (0.81, 0.76, None), "dcrl": (0.78, 0.74, None),
                                    "trans4osil": (0.14, 0.04, None), "cbmrl": (0.66, 0.44, None)},
    "multi-map/no-obstacles/coords": {"ddt": (0.90, 0.82, 0.77), "dcrl": (0.56, 0.46, 0.46),
                                      "trans4osil": (0.44, 0.37, 0.32), "cbmrl": (0.46, 0.31, 0.34)},
    "multi-map/obstacles/coords": {"ddt": (0.74, 0.73, 0.69), "dcrl": (0.51, 0.50, 0.46),
                                   "trans4osil": (0.32, 0.22, 0.21), "cbmrl": (0.37, 0.32, 0.33)},
    "single-map/no-obstacles/no-coords": {"ddt": (0.51, 0.71, None), "dcrl": (0.24, 0.01, None),
                                          "trans4osil": (0.06, 0.00, None), "cbmrl": (0.15, 0.02, None)},
    "single-map/obstacles/no-coords": {"ddt": (0.46, 0.58, None), "dcrl": (0.15, 0.00, None),
                                       "trans4osil": (0.02, 0.00, None), "cbmrl": (0.09, 0.01, None)},
    "multi-map/no-obstacles/no-coords": {"ddt": (0.83, 0.63, 0.54), "dcrl": (0.15, 0.05, 0.04),
                                         "trans4osil": (0.06, 0.01, 0.02), "cbmrl": (0.14, 0.03, 0.02)},
    "multi-map/obstacles/no-coords": {"ddt": (0.50, 0.44, 0.40), "dcrl": (0.13, 0.04, 0.08),
                                      "trans4osil": (0.02, 0.03, 0.01), "cbmrl": (0.10, 0.05, 0.06)},
}
ORDER = ["ddt", "dcrl", "cbmrl", "trans4osil", "replay", "match"]
SPLITS = ["seen", "new_demo", "new_map"]


def rank(label):
    base = label.split("+")[0].split("@")[0]
    return (ORDER.index(base) if base in ORDER else len(ORDER), label)


def fmt(x):
    return "–" if x is None else f"{x:.2f}"


def main():
    args, scoped = [], []  # scoped: (setting suffix, paper learner, label); "" applies everywhere
    it = iter(sys.argv[1:])
    for a in it:
        if a == "--row":
            spec = next(it)
            scope, _, pair = spec.rpartition(":")
            paper_name, label = pair.split("=", 1)
            scoped.append((scope, paper_name, label))
        else:
            args.append(a)

    def rows_for(setting):
        """label -> paper learner on this setting: an unscoped row, replaced by a scoped one of that learner."""
        best = {}  # paper learner -> (scope length, label)
        for scope, paper_name, label in scoped:
            if setting.endswith(scope) and len(scope) >= best.get(paper_name, (-1, ""))[0]:
                best[paper_name] = (len(scope), label)
        return {label: name for name, (_, label) in best.items()}

    board = json.load(open(args[0]) if args else sys.stdin)
    ours = {}  # (setting, label) -> split -> (mean, n)
    for e in board["entries"]:
        if e["suite"] == "vpam" and e["condition"] == "all" and e["split"] in SPLITS:
            ours.setdefault((e["setting"], e["learner"]), {})[e["split"]] = (e["success"]["mean"], e["n_seeds"])
    print("| setting | learner | paper: seen / new_demo / new_map | osil-bench: seen / new_demo / new_map | seeds |")
    print("|---|---|---|---|---|")
    for setting in PAPER:
        rows = rows_for(setting)
        paper_of = {l: l for l in PAPER[setting] if l not in rows.values()}
        paper_of.update({label: name for label, name in rows.items()})
        labels = sorted({l for (s, l) in ours if s == setting} | set(paper_of), key=rank)
        for label in labels:
            paper = PAPER[setting].get(paper_of[label]) if label in paper_of else None
            mine = ours.get((setting, label), {})
            single = setting.startswith("single-map")
            splits = SPLITS[:2] if single else SPLITS
            p = " / ".join(fmt(v) for v in paper[:len(splits)]) if paper else "–"
            o = " / ".join(fmt(mine[s][0]) if s in mine else "–" for s in splits) if mine else "not run yet"
            seeds = sorted({mine[s][1] for s in mine}) if mine else []
            n = "–" if not seeds else "/".join(str(x) for x in seeds)
            print(f"| {setting} | {label} | {p} | {o} | {n} |")


if __name__ == "__main__":
    main()
