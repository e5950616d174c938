#!/usr/bin/env python3
"""The three VPAM dataset choices, measured on the datasets themselves (docs/fidelity.md, "Three dataset choices").

1. Maze generator: the shortest-demo length of every reachable lattice goal from the centre, over N maps of each
   generator (dfs, prim), against the paper's Table 14 (demos of 10-54 steps, about 290 per map).
2. Rays from demo states on a wall line: the share of demo states (10-54-step demos) where at least one of the 8
   rays differs between collinear_rays=pass and collinear_rays=block, at ray length 1.5 and 5.
Writes a JSON summary; prints a Markdown table. Usage: scripts/dataset_choices.py BINARY OUT.json [--maps N]
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path


def demos(binary, setting, path):
    subprocess.run([binary, "demos", "--suite", "vpam", "--setting", setting, "--out", str(path)], check=True,
                   stderr=subprocess.DEVNULL)
    return json.loads(path.read_text())


def main():
    binary, out = sys.argv[1], Path(sys.argv[2])
    maps = int(sys.argv[sys.argv.index("--maps") + 1]) if "--maps" in sys.argv else 20
    grid = f"train_maps={maps},new_maps=0,val_maps=0,demos_per_map=1000"
    summary = {"maps": maps, "generators": {}, "collinear_rays": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for maze in ("dfs", "prim"):
            d = demos(binary, f"multi-map/no-obstacles/coords:{grid},min_demo_length=1,max_demo_length=500,maze={maze}",
                      Path(tmp) / f"{maze}.json")
            lengths = [demo["length"] for demo in d["demos"]]
            in_range = [n for n in lengths if 10 <= n <= 54]
            summary["generators"][maze] = {
                "goals_per_map": len(lengths) / maps,
                "mean_length": sum(lengths) / len(lengths),
                "share_beyond_54": sum(n > 54 for n in lengths) / len(lengths),
                "share_below_10": sum(n < 10 for n in lengths) / len(lengths),
                "in_10_54_per_map": len(in_range) / maps,
                "max_length": max(lengths),
                "histogram_5": {f"{lo}-{lo + 4}": sum(lo <= n <= lo + 4 for n in lengths) / maps
                                for lo in range(0, 100, 5)},
            }
        for length in (1.5, 5):
            states = {}
            for rays in ("pass", "block"):
                d = demos(binary, f"multi-map/no-obstacles/coords:{grid},ray_length={length},collinear_rays={rays}",
                          Path(tmp) / f"rays-{rays}.json")
                states[rays] = [s for demo in d["demos"] for s in demo["states"]]
            changed = sum(a[:8] != b[:8] for a, b in zip(states["pass"], states["block"]))
            summary["collinear_rays"][str(length)] = {"demo_states": len(states["pass"]),
                                                      "share_with_a_ray_changed": changed / len(states["pass"])}
    out.write_text(json.dumps(summary, indent=1) + "\n")
    print(f"| over {maps} maps | goals per map | mean length | beyond 54 | below 10 | in 10-54 per map |")
    print("|---|---|---|---|---|---|")
    for maze, g in summary["generators"].items():
        print(f"| {maze} | {g['goals_per_map']:.1f} | {g['mean_length']:.1f} | {g['share_beyond_54']:.1%} | "
              f"{g['share_below_10']:.1%} | {g['in_10_54_per_map']:.1f} |")
    for length, r in summary["collinear_rays"].items():
        print(f"rays {length}: {r['share_with_a_ray_changed']:.1%} of {r['demo_states']} demo states change")


if __name__ == "__main__":
    main()
