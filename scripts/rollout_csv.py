"""One evaluated episode of a run file, re-rendered step by step (`osil-bench render --q-probe`), for the scripts
beside this one. Run them from the repository root after building."""
import csv
import os
import subprocess
import tempfile


def rollout_rows(run, i, critics_dir, options=()):
    """The per-step CSV rows of episode i of `run` (a loaded seed_<k>.json): observation, position, nearest demo
    step and the critics' values (columns: docs/ddt.md, `render --q-probe`). critics_dir is a training checkpoint
    or a committed seed_<k>.critics; options are the run's --learner-options (key=value). Exits with a message when
    the render's episode is not the run file's (a different length: options missing)."""
    e = run["episodes"]
    with tempfile.TemporaryDirectory() as tmp:
        csv_path = os.path.join(tmp, "q.csv")
        cmd = ["build/osil-bench", "render", "--suite", run["spec"]["suite"], "--setting", run["spec"]["setting"],
               "--budget", run["spec"]["budget"]["name"], "--demo", str(e["demo"][i]), "--episode",
               str(e["episode"][i]), "--run-seed", str(run["spec"]["seed"]), "--learner", "ddt", "--model",
               critics_dir, "--q-probe", csv_path, "--out", os.path.join(tmp, "r.svg")]
        for o in options:
            cmd += ["--learner-option", o]
        subprocess.run(cmd, check=True, capture_output=True)
        rows = list(csv.DictReader(open(csv_path)))
    if len(rows) != e["steps"][i]:
        raise SystemExit(f"demo {e['demo'][i]} episode {e['episode'][i]}: the render took {len(rows)} steps, the run "
                         f"file {e['steps'][i]}: pass the run's learner options")
    return rows
