#!/usr/bin/env python3
"""Prints how one evaluated episode of a run file ended: episode_outcome.py RUN.json SPLIT DEMO EPISODE
(e.g. "success, 48 steps", "time-out, 150 steps"), read from the run file's episode table."""
import json
import sys


def main():
    path, split, demo, episode = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    e = json.load(open(path))["episodes"]
    for i, (s, d, k) in enumerate(zip(e["split"], e["demo"], e["episode"])):
        if s == split and d == demo and k == episode:
            unstable = e.get("unstable", [0] * len(e["split"]))[i]  # the column exists when an episode blew up
            what = ("success" if e["success"][i] else "simulator blew up" if unstable else
                    "failure" if e["death"][i] else "time-out")
            disturbed = ", disturbed" if e["disturbances"][i] else ""
            print(f"{what}, {e['steps'][i]} steps{disturbed}")
            return
    sys.exit(f"{path}: no episode {episode} of demo {demo} in split {split}")


if __name__ == "__main__":
    main()
