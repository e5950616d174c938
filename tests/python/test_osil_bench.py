# SPDX-License-Identifier: MIT
"""The Python module against the C++ harness: Gymnasium's API, the vectorised env, and a Python learner scored by
osil_bench.evaluate with the same episodes as the C++ learner. Run by ctest (Python.Module) with PYTHONPATH naming
the build's python/ folder and OSIL_CLI the osil-bench binary."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import osil_bench

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "baselines", "python"))
from match import Match, ScaledMatch  # noqa: E402

SETTING = "single-map/obstacles/coords"


class Module(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ds = osil_bench.Dataset.generate("vpam", SETTING, seed=0, scale="smoke")

    def test_suites_settings_and_dataset(self):
        self.assertIn("vpam", osil_bench.suites())
        self.assertIn(SETTING, osil_bench.settings("vpam"))
        seen = self.ds.split("seen")
        self.assertGreater(len(seen), 0)
        d = seen[0]
        self.assertEqual(d.states.shape[0], d.length)
        self.assertEqual(d.states.dtype, np.float32)
        self.assertEqual(d.actions.shape, (d.length, 2))
        self.assertEqual(len(self.ds.checksum), 16)
        with self.assertRaises(ValueError):
            osil_bench.Dataset.generate("vpam", "no-such-setting", scale="smoke")

    def test_env_has_gymnasiums_api(self):
        env = self.ds.make_env()
        demo = self.ds.split("seen")[0]
        self.assertEqual(env.observation_space.shape, (demo.states.shape[1],))
        self.assertTrue(np.all(env.action_space.low <= env.action_space.high))
        obs, info = env.reset(seed=7, options={"demo": demo})
        self.assertTrue(env.observation_space.contains(obs))
        self.assertIn("disturbances", info)
        again, _ = env.reset(seed=7, options={"demo": demo})
        np.testing.assert_array_equal(obs, again)  # the same seed, the same start
        steps, done = 0, False
        while not done:  # replaying the demo's actions ends the episode, by success or the time limit
            a = demo.actions[min(steps, demo.length - 1)]
            obs, reward, terminated, truncated, info = env.step(a)
            self.assertIsInstance(reward, float)
            done = terminated or truncated
            steps += 1
        self.assertLessEqual(steps, env.horizon)
        self.assertTrue(info["success"] or info["failure"] or truncated)
        self.assertFalse(info["unstable"])  # the key is there for every suite; the maze never blows up
        with self.assertRaises(ValueError):
            env.step(np.zeros(5, np.float32))

    def test_vector_env_steps_as_single_envs(self):
        demos = self.ds.split("seen")[:4]
        venv = self.ds.make_vector_env(4)
        obs = venv.reset([1, 2, 3, 4], demos)
        singles = [self.ds.make_env() for _ in range(4)]
        first = [e.reset(seed=s, options={"demo": d})[0] for e, s, d in zip(singles, [1, 2, 3, 4], demos)]
        np.testing.assert_array_equal(obs, np.stack(first))
        rng = np.random.default_rng(0)
        for _ in range(10):
            actions = rng.uniform(-1, 1, size=(4, 2)).astype(np.float32)
            vobs, vrew, vterm, vtrunc, _, _ = venv.step(actions)
            for i, e in enumerate(singles):
                if vterm[i] or vtrunc[i]:
                    continue
                o, r, te, tr, _ = e.step(actions[i])
                np.testing.assert_array_equal(vobs[i], o)
                self.assertEqual(vrew[i], r)

    def test_vector_env_autoreset_follows_its_schedule(self):
        # Env i's k-th episode: seed seeds[i] + k * n, demo pool[(i + k * n) % len(pool)], restarted inside step().
        pool, seeds, n = self.ds.split("seen")[:3], [10, 11, 12, 13], 4
        venv = self.ds.make_vector_env(n, autoreset=True)
        self.assertTrue(venv.autoreset)
        obs = venv.reset(seeds, pool)
        singles = [self.ds.make_env() for _ in range(n)]
        episode = [0] * n
        for i, e in enumerate(singles):
            np.testing.assert_array_equal(obs[i], e.reset(seed=seeds[i], options={"demo": pool[i % 3]})[0])
        np.testing.assert_array_equal(venv.demo_indices, [0, 1, 2, 0])
        rng, restarts = np.random.default_rng(0), 0
        for _ in range(80):
            actions = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
            vobs, vrew, vterm, vtrunc, _, _ = venv.step(actions)
            for i, e in enumerate(singles):
                o, r, te, tr, _ = e.step(actions[i])
                self.assertEqual((vrew[i], vterm[i], vtrunc[i]), (r, te, tr))
                if te or tr:
                    restarts += 1
                    np.testing.assert_array_equal(venv.final_obs[i], o)
                    episode[i] += 1
                    k = episode[i]
                    o = e.reset(seed=seeds[i] + k * n, options={"demo": pool[(i + k * n) % 3]})[0]
                    self.assertEqual(venv.demo_indices[i], (i + k * n) % 3)
                np.testing.assert_array_equal(vobs[i], o)
        self.assertGreater(restarts, 4)

    def test_a_python_learner_scores_as_the_cpp_learner(self):
        with tempfile.TemporaryDirectory() as out:
            board = osil_bench.evaluate(Match(), "vpam", [SETTING], name="py-match", seeds=1, budget="smoke",
                                        out=out)
            self.assertTrue(any(e["learner"] == "py-match@smoke" for e in board["entries"]))
            subprocess.run([os.environ["OSIL_CLI"], "run", "--suite", "vpam", "--setting", SETTING, "--learner",
                            "match", "--seeds", "1", "--budget", "smoke", "--out", out], check=True,
                           capture_output=True)
            cell = os.path.join(out, "vpam", SETTING)
            py = json.load(open(os.path.join(cell, "py-match@smoke", "seed_0.json")))
            cpp = json.load(open(os.path.join(cell, "match@smoke", "seed_0.json")))
            self.assertEqual(py["episodes"], cpp["episodes"])
            self.assertEqual(py["metrics"], cpp["metrics"])
            self.assertEqual(py["spec"]["learner"], "py-match")
            # One leaderboard holds both, and the run files verify like any other.
            subprocess.run([os.environ["OSIL_CLI"], "verify", out, "--no-datasets"], check=True, capture_output=True)

    def test_a_trained_python_learner_and_bad_names(self):
        with tempfile.TemporaryDirectory() as out:
            learner = ScaledMatch()
            osil_bench.evaluate(learner, "vpam", [SETTING], name="py-scaled-match", seeds=1, budget="smoke", out=out)
            self.assertIsNotNone(learner.scale)  # train() ran on the seen demos
            with self.assertRaises(ValueError):
                osil_bench.evaluate(Match(), "vpam", [SETTING], name="Bad Name", seeds=1, budget="smoke", out=out)


if __name__ == "__main__":
    unittest.main()
