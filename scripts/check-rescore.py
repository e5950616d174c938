#!/usr/bin/env python3
"""Plays committed evaluations again (docs/reliability.md). Under the given result folders, every run file with a
saved model (seed_<k>.model) is re-scored with `osil-bench run --model`, and every replay and match run file of the
default configuration is rerun, each into a scratch folder with the binary given. The new episode table must equal
the committed one row for row, in every column both have; episodes the new binary flags (the MuJoCo blow-up check's
`unstable` column) are counted. Exit 1 on any difference or failed run.

Usage: scripts/check-rescore.py [--bin build/osil-bench] [--jobs 2] [--seeds 0,1,2] [--what models,replay,match]
                               FOLDER...
e.g.   scripts/check-rescore.py results/gymnasium results/metaworld results/manipulation
"""
import argparse
import concurrent.futures
import glob
import json
import os
import subprocess
import sys
import tempfile


def jobs_under(folders, seeds, what):
    """(run file, arguments of `run`, its episode table) for every run file to play again."""
    for folder in folders:
        for run in sorted(glob.glob(os.path.join(folder, "**", "seed_*.json"), recursive=True)):
            try:
                j = json.load(open(run))
                spec, protocol = j["spec"], j["protocol"]
            except (ValueError, KeyError):
                continue  # not a finished run file of this schema (a failed cell, an older schema)
            if seeds is not None and spec["seed"] not in seeds:
                continue
            model = run[: -len(".json")] + ".model"
            if os.path.isdir(model) and "models" in what:
                extra = ["--model", model]
            elif spec["learner"] in what and spec["learner"] in ("replay", "match") and not spec.get("variant"):
                extra = []
            else:
                continue
            args = ["--suite", spec["suite"], "--setting", spec["setting"], "--learner", spec["learner"],
                    "--seeds", "1", "--first-seed", str(spec["seed"]), "--budget", spec["budget"]["name"],
                    "--dataset-seed", str(j["dataset"]["seed"]),
                    "--splits", ",".join(sorted(protocol["splits_scored"]))] + extra
            yield run, args, j["episodes"]


def play(binary, run, args, committed, scratch):
    out = tempfile.mkdtemp(dir=scratch)
    p = subprocess.run([binary, "run", *args, "--out", out, "--quiet", "--no-progress"], capture_output=True,
                       text=True)
    if p.returncode != 0:
        return run, f"run failed ({p.returncode}): {p.stderr.strip().splitlines()[-1:]}", 0
    new = glob.glob(os.path.join(out, "**", "seed_*.json"), recursive=True)
    if len(new) != 1:
        return run, f"{len(new)} run files written", 0
    a, b = committed, json.load(open(new[0]))["episodes"]
    unstable = sum(b.get("unstable", []))
    for k in a:
        if k in b and a[k] != b[k]:
            rows = sum(1 for x, y in zip(a[k], b[k]) if x != y) + abs(len(a[k]) - len(b[k]))
            return run, f"column '{k}' differs in {rows} rows", unstable
    return run, None, unstable


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--bin", default="build/osil-bench")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", help="only these run seeds, comma-separated")
    ap.add_argument("--what", default="models,replay,match", help="which run files: saved models, replay, match")
    a = ap.parse_args()
    seeds = None if a.seeds is None else {int(s) for s in a.seeds.split(",")}
    todo = list(jobs_under(a.folders, seeds, set(a.what.split(","))))
    if not todo:
        sys.exit("check-rescore: no run file with a model, or of replay or match, under " + " ".join(a.folders))
    os.environ.update(OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")  # one thread per run, as the campaign's
    problems = unstable = 0
    with tempfile.TemporaryDirectory() as scratch, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for run, problem, u in pool.map(lambda t: play(a.bin, *t, scratch), todo):
            unstable += u
            if problem:
                problems += 1
                print(f"{run}: {problem}")
            elif u:
                print(f"{run}: same episodes, {u} unstable")
    print(f"check-rescore: {len(todo)} run files played again, {len(todo) - problems} with the same episode table, "
          f"{unstable} unstable episodes")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
