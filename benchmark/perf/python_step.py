# SPDX-License-Identifier: MIT
"""Env steps per second from Python (docs/python.md): one env stepped call by call, and a vectorised env of N envs
stepped in one call without the GIL, on the setting and actions of BM_VpamEnvStep (benchmark/perf/vpam_perf.cc:
the demo's actions with +-0.05 noise, episodes restarted when they end). Compare with that benchmark's steps_per_s
measured right after it on the same machine. Both count CPU time of the one thread that steps (time.process_time,
Google Benchmark's CPU column), so that a busy machine slows neither reading:
    ./osil-bench python benchmark/perf/python_step.py
    build/osil_perf --benchmark_filter=BM_VpamEnvStep
"""
import time

import numpy as np

import osil_bench

SETTING = "single-map/obstacles/coords"


def single(ds, steps):
    env, seen, rng = ds.make_env(), ds.split("seen"), np.random.default_rng(1)
    demo_i, t = 0, 0
    demo = seen[0]
    actions = demo.actions
    env.reset(seed=0, options={"demo": demo})
    start = time.process_time()
    for _ in range(steps):
        a = actions[min(t, len(actions) - 1)] + rng.uniform(-0.05, 0.05, 2).astype(np.float32)
        _, _, terminated, truncated, _ = env.step(a)
        t += 1
        if terminated or truncated:
            demo_i += 1
            demo = seen[demo_i % len(seen)]
            actions = demo.actions
            env.reset(seed=demo_i, options={"demo": demo})
            t = 0
    return steps / (time.process_time() - start)


def vector(ds, n, steps):
    seen, rng = ds.split("seen"), np.random.default_rng(1)
    # Every seen demo's actions, padded with its last one: the actions of all envs by one indexing per step.
    longest = max(d.length for d in seen)
    table = np.stack([np.concatenate([d.actions, np.repeat(d.actions[-1:], longest - d.length, 0)]) for d in seen])
    which = np.arange(n) % len(seen)
    venv = ds.make_vector_env(n)
    venv.reset(list(range(n)), [seen[i] for i in which])
    t = np.zeros(n, dtype=int)
    episode = n
    start = time.process_time()
    for _ in range(steps // n):
        a = table[which, np.minimum(t, longest - 1)] + rng.uniform(-0.05, 0.05, (n, 2)).astype(np.float32)
        _, _, terminated, truncated, _, _ = venv.step(a)
        t += 1
        for i in np.flatnonzero(terminated | truncated):
            episode += 1
            which[i] = episode % len(seen)
            venv.reset_one(int(i), episode, seen[which[i]])
            t[i] = 0
    return (steps // n) * n / (time.process_time() - start)


def vector_autoreset(ds, n, steps):
    seen, rng = ds.split("seen"), np.random.default_rng(1)
    longest = max(d.length for d in seen)
    table = np.stack([np.concatenate([d.actions, np.repeat(d.actions[-1:], longest - d.length, 0)]) for d in seen])
    venv = ds.make_vector_env(n, autoreset=True)  # ended envs restart inside step(), on the seen demos in turn
    venv.reset(list(range(n)), seen)
    t = np.zeros(n, dtype=int)
    start = time.process_time()
    for _ in range(steps // n):
        a = table[venv.demo_indices, np.minimum(t, longest - 1)] + rng.uniform(-0.05, 0.05, (n, 2)).astype(np.float32)
        _, _, terminated, truncated, _, _ = venv.step(a)
        t += 1
        t[terminated | truncated] = 0
    return (steps // n) * n / (time.process_time() - start)


def main():
    ds = osil_bench.Dataset.generate("vpam", SETTING, seed=0)
    print(f"single env, one call per step: {single(ds, 200000):,.0f} steps/s")
    for n in (16, 64, 256):
        print(f"vector env, {n} envs per call: {vector(ds, n, 400000):,.0f} steps/s")
    for n in (16, 64, 256):
        print(f"vector env with autoreset, {n} envs per call: {vector_autoreset(ds, n, 400000):,.0f} steps/s")


if __name__ == "__main__":
    main()
