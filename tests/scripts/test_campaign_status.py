"""scripts/campaign_status.py on a plan whose cells are in every state: done, training, left by a killed worker
(with and without a checkpoint, or whose pid now names another process), a run file of another configuration,
waiting."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "campaign_status.py")
SPLITS = ["seen", "val_demo", "new_demo"]


def cell(setting, seed, config_hash="abc"):
    return {"budget": "quick", "learner": "ddt", "learner_config_hash": config_hash, "learner_options": [],
            "path": f"results/vpam/{setting}/ddt/seed_{seed}.json", "seed": seed, "setting": setting,
            "splits": SPLITS, "suite": "vpam", "variant": ""}


def write(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f)


class CampaignStatus(unittest.TestCase):
    def run_status(self, root, *args):
        return subprocess.run([sys.executable, SCRIPT, *args], cwd=root, capture_output=True, text=True)

    def test_every_state_of_a_cell(self):
        with tempfile.TemporaryDirectory() as root:
            cells = [cell("a", 0), cell("a", 1), cell("a", 2), cell("a", 3), cell("a", 4), cell("a", 5)]
            write(os.path.join(root, "p.plan.json"), {"cells": cells})
            base = lambda i: os.path.join(root, cells[i]["path"][:-5])  # noqa: E731
            run = {"status": "ok", "spec": {"learner_config_hash": "abc", "splits": SPLITS}}
            write(base(0) + ".json", run)  # done
            write(base(5) + ".json", dict(run, spec={"learner_config_hash": "other", "splits": SPLITS}))  # not its
            host = socket.gethostname()
            write(base(1) + ".claim", {"host": host, "pid": os.getpid()})  # training, a quarter through
            write(base(1) + ".ckpt/state.json",
                  {"env_steps": 50000, "config": {"env_steps": 200000}, "time_s": {"update": 600.0, "act": 0.0}})
            gone = subprocess.Popen(["true"])
            gone.wait()
            write(base(2) + ".claim", {"host": host, "pid": gone.pid})  # its worker was killed before a checkpoint
            write(base(3) + ".ckpt/state.json",  # a supervised learner's checkpoint, nobody on it
                  {"bc_loss": 0.1, "updates": 40000, "update_s": 400.0, "config": {"updates": 50000}})
            out = self.run_status(root, "p.plan.json")
            self.assertEqual(out.returncode, 0, out.stderr)
            lines = out.stdout.splitlines()
            self.assertEqual(lines[0], "p.plan.json: 1 / 6 cells done, 3 started, 2 waiting")
            self.assertIn(f"  training: a ddt seed 1 [{host}:{os.getpid()}]: 25% at its checkpoint", out.stdout)
            self.assertIn("10 min of learner time, ~30 min left", out.stdout)  # 600 s for 25%: 1,800 s to go
            self.assertIn(f"  claim left by a process that is gone: a ddt seed 2 [{host}:{gone.pid}]: no checkpoint",
                          out.stdout)
            self.assertIn("  resumable (no worker): a ddt seed 3: 80%", out.stdout)
            self.assertNotIn("seed 4", out.stdout)
            self.assertNotIn("seed 5", out.stdout)

    def test_another_hosts_claim_counts_as_held(self):
        with tempfile.TemporaryDirectory() as root:
            cells = [cell("b", 0)]
            write(os.path.join(root, "p.plan.json"), {"cells": cells})
            write(os.path.join(root, cells[0]["path"][:-5] + ".claim"), {"host": "elsewhere", "pid": 1, "task": "t7"})
            out = self.run_status(root, "p.plan.json")
            self.assertIn("  training: b ddt seed 0 [elsewhere:1 (t7)]: no checkpoint yet", out.stdout)

    def test_a_reused_pid_or_an_earlier_boot_is_a_gone_holder(self):
        with tempfile.TemporaryDirectory() as root:
            cells = [cell("d", 0), cell("d", 1), cell("d", 2)]
            write(os.path.join(root, "p.plan.json"), {"cells": cells})
            host, pid = socket.gethostname(), os.getpid()
            with open(f"/proc/{pid}/stat") as f:
                start = int(f.read().rsplit(")", 1)[1].split()[19])
            with open("/proc/sys/kernel/random/boot_id") as f:
                boot = f.read().strip()
            for i, (b, s) in enumerate([(boot, start), (boot, start + 1), ("another-boot", start)]):
                write(os.path.join(root, cells[i]["path"][:-5] + ".claim"),
                      {"host": host, "pid": pid, "boot": b, "start": s})
            out = self.run_status(root, "p.plan.json")
            self.assertIn(f"  training: d ddt seed 0 [{host}:{pid}]", out.stdout)
            self.assertIn(f"  claim left by a process that is gone: d ddt seed 1 [{host}:{pid}]", out.stdout)
            self.assertIn(f"  claim left by a process that is gone: d ddt seed 2 [{host}:{pid}]", out.stdout)

    def test_a_bad_plan_is_named_and_fails(self):
        with tempfile.TemporaryDirectory() as root:
            with open(os.path.join(root, "bad.plan.json"), "w") as f:
                f.write("{not json")
            write(os.path.join(root, "cell.plan.json"), {"cells": [cell("c", 0), {"setting": "c", "seed": 1}]})
            out = self.run_status(root, "bad.plan.json", "missing.plan.json", "cell.plan.json")
            self.assertEqual(out.returncode, 2)
            self.assertIn("cannot read plan 'cell.plan.json': cell 1 lacks a path", out.stderr)
            self.assertNotIn("Traceback", out.stderr)
            self.assertIn("cannot read plan 'bad.plan.json'", out.stderr)
            self.assertIn("cannot read plan 'missing.plan.json'", out.stderr)


if __name__ == "__main__":
    unittest.main()
