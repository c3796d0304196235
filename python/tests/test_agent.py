# SPDX-License-Identifier: Apache-2.0
"""The Python module against a pure-Python environment: training, acting, the config's
attributes, save / load / export, callbacks, and every kind of bad input raising a clear
Python exception (never a crash)."""
import math
import os
import tempfile
import threading
import unittest

import numpy as np

import hympo
from pendulum_env import PendulumGears


def make_agent(seed=1, **kw):
    cfg = hympo.AgentConfig.small()
    cfg.batch_size = 32
    cfg.warmup_steps = 200
    return hympo.Agent(obs_dims=3, continuous=1, choices=[2], low=[-1.0], high=[1.0], config=cfg, seed=seed, **kw)


class ConfigTest(unittest.TestCase):
    def test_fields_read_and_write_by_attribute(self):
        cfg = hympo.AgentConfig.small()
        self.assertEqual(cfg.batch_size, 64)
        self.assertEqual(cfg.mpo.action_samples, 20)
        cfg.mpo.action_samples = 7
        cfg.mpo.policy_optimizer.learning_rate = 3e-4
        cfg.policy.hidden = [32, 16]
        d = cfg.to_dict()
        self.assertEqual(d["mpo.action_samples"], 7)
        self.assertAlmostEqual(d["mpo.policy_optimizer.learning_rate"], 3e-4)
        self.assertEqual(d["policy.hidden"], [32, 16])

    def test_unknown_field_and_wrong_type_are_named(self):
        cfg = hympo.AgentConfig.small()
        with self.assertRaisesRegex(AttributeError, 'no config field "batch_sise"'):
            cfg.batch_sise = 3
        with self.assertRaisesRegex(AttributeError, 'no config field "mpo.epsilonn"'):
            cfg.mpo.epsilonn
        with self.assertRaisesRegex(TypeError, 'config field "batch_size": cannot take 1.5'):
            cfg.batch_size = 1.5
        with self.assertRaisesRegex(TypeError, "normalize_observations"):
            cfg.normalize_observations = 1

    def test_invalid_value_raises_value_error_naming_the_field(self):
        cfg = hympo.AgentConfig.small()
        cfg.batch_size = 0
        with self.assertRaisesRegex(ValueError, "AgentConfig.batch_size"):
            hympo.Agent(obs_dims=3, continuous=1, choices=[2], config=cfg)


class SpaceTest(unittest.TestCase):
    def test_a_space_the_module_did_not_compile_runs_on_the_run_time_space(self):
        self.assertNotIn((7, [9, 9]), hympo.supported_spaces())
        agent = hympo.Agent(obs_dims=3, continuous=7, choices=[9, 9])
        self.assertEqual(agent.space, "c7;d9,9")
        c, d = agent.act(np.zeros(3))
        self.assertEqual((c.shape, d.shape), ((7,), (2,)))
        self.assertTrue(all(0 <= k < 9 for k in d))

    def test_an_invalid_space_is_refused_naming_it(self):
        with self.assertRaisesRegex(ValueError, r"choices\[1\] = 1"):
            hympo.Agent(obs_dims=3, continuous=1, choices=[2, 1])
        with self.assertRaisesRegex(ValueError, "no dimension"):
            hympo.Agent(obs_dims=3)

    def test_bounds_must_match_the_continuous_dims(self):
        with self.assertRaisesRegex(ValueError, "low and high need 1 entries"):
            hympo.Agent(obs_dims=3, continuous=1, choices=[2], low=[-1.0, -1.0], high=[1.0])


class TrainTest(unittest.TestCase):
    def test_the_training_env_is_refused_as_eval_env(self):
        env = PendulumGears()
        with self.assertRaisesRegex(ValueError, "eval_env is the training env itself"):
            make_agent().train(env, steps=300, eval_env=env, eval_every=100, eval_episodes=1, progress_seconds=0)

    def test_train_act_evaluate(self):
        agent = make_agent()
        r = agent.train(PendulumGears(), steps=1000, eval_env=PendulumGears(), eval_every=500, eval_episodes=1,
                        progress_seconds=0)
        self.assertEqual(r.env_steps, 1000)
        self.assertEqual(r.episodes, 5)
        self.assertEqual(r.learner_steps, 801)  # one per env step after the 200-step warm-up
        self.assertEqual([s for s, _ in r.evals], [500, 1000])
        self.assertTrue(math.isfinite(r.eval_return))
        cont, disc = agent.act(np.array([1.0, 0.0, 0.0]))
        self.assertEqual(cont.shape, (1,))
        self.assertEqual(disc.shape, (1,))
        self.assertTrue(-1.0 <= cont[0] <= 1.0)
        self.assertIn(int(disc[0]), (0, 1))
        cb, db = agent.act(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.5]]))
        self.assertEqual(cb.shape, (2, 1))
        self.assertEqual(db.shape, (2, 1))
        self.assertEqual(cb[0, 0], cont[0])  # a batch row is the single observation's action
        ret = agent.evaluate(PendulumGears(), episodes=2)
        self.assertTrue(-2000 < ret <= 0)

    def test_same_seed_same_run(self):
        a = make_agent(seed=5).train(PendulumGears(), steps=600, progress_seconds=0)
        b = make_agent(seed=5).train(PendulumGears(), steps=600, progress_seconds=0)
        self.assertEqual(a.train_return, b.train_return)

    def test_callback_sees_episodes_and_stops_training(self):
        seen = []

        def cb(info):
            seen.append(info["event"])
            return info["event"] == "episode" and info["episode"] >= 2

        r = make_agent().train(PendulumGears(), steps=5000, callback=cb, progress_seconds=0)
        self.assertTrue(r.stopped_by_callback)
        self.assertEqual(r.episodes, 2)
        self.assertEqual(seen, ["episode", "episode"])

    def test_save_load_export(self):
        agent = make_agent()
        agent.train(PendulumGears(), steps=400, progress_seconds=0)
        with tempfile.TemporaryDirectory() as d:
            ck, pol = os.path.join(d, "a.hympo"), os.path.join(d, "p.hympo")
            agent.save(ck)
            back = hympo.Agent.load(ck)
            self.assertEqual(back.space, "c1;d2")
            self.assertEqual(back.total_env_steps, 400)
            obs = np.array([0.3, -0.9, 1.2])
            for x, y in zip(agent.act(obs), back.act(obs)):
                np.testing.assert_array_equal(x, y)
            agent.export_policy(pol)
            runner = hympo.PolicyRunner(pol)
            for x, y in zip(agent.act(obs), runner.act(obs)):
                np.testing.assert_array_equal(x, y)
            with open(ck, "r+b") as f:  # a flipped byte: a checksum error, not a crash
                f.seek(40)
                b = f.read(1)
                f.seek(40)
                f.write(bytes([b[0] ^ 0xFF]))
            with self.assertRaises(hympo.CheckpointError):
                hympo.Agent.load(ck)
            with self.assertRaises(OSError):
                hympo.Agent.load(os.path.join(d, "missing.hympo"))


class Raising(PendulumGears):
    def step(self, action):
        if self.t == 30:
            raise KeyError("the robot's driver failed")
        return super().step(action)


class NaNObs(PendulumGears):
    def step(self, action):
        obs, r, term, trunc, info = super().step(action)
        obs[1] = float("nan")
        return obs, r, term, trunc, info


class ShortObs(PendulumGears):
    def step(self, action):
        obs, r, term, trunc, info = super().step(action)
        return obs[:2], r, term, trunc, info


class FourTuple(PendulumGears):
    def step(self, action):
        obs, r, term, trunc, info = super().step(action)
        return obs, r, term or trunc, info


class BadInputTest(unittest.TestCase):
    def test_an_exception_in_step_reaches_the_caller_unchanged_and_the_agent_stays_usable(self):
        agent = make_agent()
        with self.assertRaisesRegex(KeyError, "the robot's driver failed"):
            agent.train(Raising(), steps=500, progress_seconds=0)
        with tempfile.TemporaryDirectory() as d:
            ck = os.path.join(d, "a.hympo")
            agent.save(ck)
            back = hympo.Agent.load(ck)
            back.train(PendulumGears(), steps=300, progress_seconds=0)
        r = agent.train(PendulumGears(), steps=300, progress_seconds=0)
        self.assertEqual(r.env_steps, 300)

    def test_an_agent_is_used_by_one_thread_at_a_time(self):
        # Two threads training one agent crashed (SIGFPE) in 3 of 4 runs: the module releases
        # the GIL while training. Now every call from another thread raises, naming both.
        agent = make_agent()
        started, checked = threading.Event(), threading.Event()
        errors = []

        def cb(info):
            started.set()
            checked.wait(30)
            return True

        def worker():
            try:
                agent.train(PendulumGears(), steps=2000, callback=cb, progress_seconds=0)
            except Exception as e:  # pragma: no cover - reported below
                errors.append(e)

        t = threading.Thread(target=worker)
        t.start()
        self.assertTrue(started.wait(30))
        try:
            for call in (lambda: agent.train(PendulumGears(), steps=100, progress_seconds=0),
                         lambda: agent.evaluate(PendulumGears(), episodes=1),
                         lambda: agent.act(np.zeros(3)),
                         lambda: agent.save(os.path.join(tempfile.gettempdir(), "never.hympo"))):
                with self.assertRaisesRegex(RuntimeError, "is running Agent.train on another thread"):
                    call()
            self.assertEqual(agent.space, "c1;d2")  # immutable facts: any thread
        finally:
            checked.set()
            t.join()
        self.assertEqual(errors, [])
        r = agent.train(PendulumGears(), steps=100, progress_seconds=0)  # free again
        self.assertEqual(r.env_steps, 100)

    def test_a_callback_may_act_and_save_but_not_train_again(self):
        agent = make_agent()
        with tempfile.TemporaryDirectory() as d:
            ck = os.path.join(d, "cb.hympo")
            done = []

            def cb(info):
                if info["event"] == "episode":
                    agent.act(np.zeros(3))
                    agent.save(ck)
                    done.append(1)
                    return True
                return False

            agent.train(PendulumGears(), steps=2000, callback=cb, progress_seconds=0, threaded=True)
            self.assertEqual(done, [1])
            self.assertGreater(hympo.Agent.load(ck).total_env_steps, 0)

            def nested(info):
                agent.train(PendulumGears(), steps=10, progress_seconds=0)

            with self.assertRaisesRegex(RuntimeError, "train calls cannot nest"):
                agent.train(PendulumGears(), steps=2000, callback=nested, progress_seconds=0)

    def test_bad_observations_name_what_is_wrong(self):
        agent = make_agent()
        with self.assertRaisesRegex(hympo.EnvironmentError, r"step\(\): observation\[1\] = nan is not finite"):
            agent.train(NaNObs(), steps=100, progress_seconds=0)
        with self.assertRaisesRegex(ValueError, r"the observation has 2 entries; expected 3"):
            agent.train(ShortObs(), steps=100, progress_seconds=0)
        with self.assertRaisesRegex(hympo.EnvironmentError, r"must return \(obs, reward, terminated, truncated, info\)"):
            agent.train(FourTuple(), steps=100, progress_seconds=0)
        with self.assertRaisesRegex(ValueError, r"observations must have shape \(3,\)"):
            agent.act(np.zeros(4))


if __name__ == "__main__":
    unittest.main()
