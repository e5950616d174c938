# SPDX-License-Identifier: MIT
"""Learners in Python, scored by the same harness as the C++ ones (docs/python.md).

Match: the match baseline in numpy, the same arithmetic as baselines/match/match.cc (float32, the distance summed
one dimension after another, ties to the earliest step), so it gives the C++ learner's episodes exactly
(tests/python/test_osil_bench.py checks it).

ScaledMatch: match on standardised coordinates; train() fits each observation dimension's spread on the seen demos
(never a validation or test demo).

    ./osil-bench python baselines/python/match.py --budget smoke --out out/python
"""
import argparse

import numpy as np

import osil_bench


class MatchImitator:
    def __init__(self, demo, scale=None):
        self.states = demo.states
        self.actions = demo.actions
        self.scale = scale

    def __call__(self, obs):
        states, obs = self.states, np.asarray(obs, dtype=np.float32)
        if self.scale is not None:
            states, obs = states / self.scale, obs / self.scale
        d2 = np.zeros(len(states), dtype=np.float32)
        for k in range(states.shape[1]):  # one dimension after another, as the C++ loop sums
            diff = states[:, k] - obs[k]
            d2 += diff * diff
        return self.actions[int(np.argmin(d2))]  # argmin: the earliest of equal distances


class Match:
    def config(self):
        return {"distance": "L2 over the full observation", "ties": "earliest step", "language": "python"}

    def imitator(self, demo):
        return MatchImitator(demo)


class ScaledMatch:
    def __init__(self):
        self.scale = None

    def config(self):
        return {"distance": "L2 over observations standardised on the seen demos", "ties": "earliest step"}

    def train(self, ctx):
        states = np.concatenate([d.states for d in ctx["seen"]])
        self.scale = np.maximum(states.std(axis=0), 1e-3).astype(np.float32)

    def imitator(self, demo):
        return MatchImitator(demo, self.scale)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--suite", default="vpam")
    p.add_argument("--setting", default="single-map/obstacles/coords")
    p.add_argument("--budget", default="smoke")
    p.add_argument("--seeds", type=int, default=1)
    p.add_argument("--out", default="out/python")
    a = p.parse_args()
    for name, learner in (("py-match", Match()), ("py-scaled-match", ScaledMatch())):
        board = osil_bench.evaluate(learner, a.suite, [a.setting], name=name, seeds=a.seeds, budget=a.budget,
                                    out=a.out)
    for e in board["entries"]:
        if e["condition"] == "all":
            print(f'{e["learner"]:>24} {e["split"]:>9} {e["success"]["mean"]:.3f}')


if __name__ == "__main__":
    main()
