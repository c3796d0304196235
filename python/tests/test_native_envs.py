# SPDX-License-Identifier: Apache-2.0
"""hympo's C++ environments from Python: gymnasium's API for other libraries, and a training
run on them that gives the C++ program's result bit for bit."""
import json
import os
import subprocess
import unittest

import numpy as np

import hympo


class NativeEnvTest(unittest.TestCase):
    def test_gymnasium_api_and_reproducible_resets(self):
        env = hympo.envs.PendulumGears()
        self.assertEqual((env.obs_dims, env.continuous, env.choices), (3, 1, [2]))
        np.testing.assert_array_equal(env.low, [-1.0])
        obs, info = env.reset(seed=4)
        self.assertEqual(obs.shape, (3,))
        self.assertEqual(info, {})
        again, _ = hympo.envs.PendulumGears().reset(seed=4)
        np.testing.assert_array_equal(obs, again)
        # cos, sin of the angle: a unit vector.
        self.assertAlmostEqual(float(obs[0] ** 2 + obs[1] ** 2), 1.0, places=6)
        steps = 0
        while True:
            obs, r, terminated, truncated, _ = env.step((np.array([0.3]), np.array([1])))
            steps += 1
            self.assertLessEqual(r, 0.0)  # the pendulum's reward is a cost
            self.assertFalse(terminated)
            if truncated:
                break
        self.assertEqual(steps, 200)  # gym's time limit: truncated, never terminated

    def test_bad_actions_are_named(self):
        env = hympo.envs.PendulumGears()
        env.reset(seed=0)
        with self.assertRaisesRegex(ValueError, r"discrete\[0\] = 2 is outside \[0, 2\)"):
            env.step((np.array([0.0]), np.array([2])))
        with self.assertRaisesRegex(ValueError, "needs 1 continuous and 1 discrete"):
            env.step((np.array([0.0, 1.0]), np.array([0])))
        with self.assertRaisesRegex(TypeError, "tuple"):
            env.step(np.array([0.0, 1.0]))

    def test_for_env_refuses_a_python_object(self):
        with self.assertRaisesRegex(TypeError, r"not a C\+\+ environment"):
            hympo.Agent.for_env(object())

    def test_a_run_on_the_cpp_pendulum_matches_hympo_pendulum(self):
        exe = os.environ.get("HYMPO_PENDULUM")
        if not exe:
            self.skipTest("HYMPO_PENDULUM (the hympo_pendulum program) is not given")
        out = subprocess.run([exe, "--seed", "3", "--steps", "2000", "--eval-every", "1000",
                              "--periodic-eval-episodes", "1", "--eval-episodes", "2"],
                             check=True, capture_output=True, text=True).stdout
        want = json.loads(out.strip().splitlines()[-1])
        cfg = hympo.AgentConfig.small()
        cfg.batch_size = 32  # hympo_pendulum's preset (experiments/pendulum/train.hpp)
        env, eval_env = hympo.envs.PendulumGears(), hympo.envs.PendulumGears()
        agent = hympo.Agent.for_env(env, config=cfg, seed=3)
        r = agent.train(env, steps=2000, eval_env=eval_env, eval_every=1000, eval_episodes=1, progress_seconds=0)
        got = agent.evaluate(eval_env, episodes=2)
        self.assertEqual(got, want["eval_return"])  # bit for bit
        self.assertEqual(r.train_return, want["train_return"])
        self.assertEqual((r.episodes, r.learner_steps), (want["episodes"], want["learner_steps"]))


@unittest.skipUnless(hasattr(hympo.envs, "PegInHole"), "the module was built without ODE")
class PegInHoleTest(unittest.TestCase):
    def test_modes_move_the_hand_at_the_papers_two_speeds(self):
        for cls, dims in ((hympo.envs.PegInHole, 12), (hympo.envs.PegInHoleSawyer, 26)):
            env = cls()
            self.assertEqual((env.obs_dims, env.continuous, env.choices), (dims, 3, [2]))
            obs, _ = env.reset(seed=3)
            again, _ = cls().reset(seed=3)
            np.testing.assert_array_equal(obs, again)
            for mode, speed in ((0, 0.07), (1, 0.01)):  # coarse, fine
                env.reset(seed=3)
                for _ in range(6):
                    obs, r, terminated, truncated, _ = env.step((np.array([1.0, 0.0, 0.0]), np.array([mode])))
                    self.assertFalse(terminated or truncated)
                # observation 3: the hand's x velocity over 0.07 m/s (the command has ramped to it).
                self.assertAlmostEqual(obs[3] * 0.07, speed, delta=0.02 * speed, msg=f"{env.name} mode {mode}")

    def test_a_short_run_trains_on_it(self):
        # On the module's compiled 3,2 space if it has one, else on the run-time-sized space.
        cfg = hympo.AgentConfig.small()
        cfg.batch_size = 16
        cfg.warmup_steps = 100
        env = hympo.envs.PegInHole()
        agent = hympo.Agent.for_env(env, config=cfg, seed=2)
        r = agent.train(env, steps=300, progress_seconds=0)
        self.assertEqual((r.env_steps, r.learner_steps), (300, 201))
        cont, disc = agent.act(env.reset(seed=1)[0])
        self.assertEqual((cont.shape, disc.shape), ((3,), (1,)))


class AnyModuleTest(unittest.TestCase):
    def test_an_agent_of_another_shape_is_refused_naming_both(self):
        # A C++ environment steps in C++ on any module (its compiled space or the run-time-sized
        # one); an agent of another shape is refused before the first step.
        agent = hympo.Agent(obs_dims=3, continuous=1, choices=[3])
        with self.assertRaisesRegex(ValueError, r"choices=\[2\]; this agent has continuous=1, choices=\[3\]"):
            agent.train(hympo.envs.PendulumGears(), steps=10, progress_seconds=0)


@unittest.skipUnless(hasattr(hympo.envs, "LunarLander"), "the module was built without Box2D")
class LunarLanderTest(unittest.TestCase):
    def test_an_unpowered_lander_ends_terminated_with_the_crash_or_rest_reward(self):
        env = hympo.envs.LunarLander()
        self.assertEqual((env.obs_dims, env.continuous, env.choices), (8, 1, [4]))
        obs, _ = env.reset(seed=5)
        again, _ = hympo.envs.LunarLander().reset(seed=5)
        np.testing.assert_array_equal(obs, again)
        for step in range(1000):
            obs, r, terminated, truncated, _ = env.step((np.array([0.0]), np.array([0])))  # no engine
            if terminated or truncated:
                break
        self.assertTrue(terminated, f"still flying after {step + 1} steps")
        self.assertEqual(abs(r), 100.0)  # the crash's -100 or coming to rest's +100


class InterruptTest(unittest.TestCase):
    def test_ctrl_c_stops_training_on_a_cpp_environment(self):
        import _thread
        import threading
        import time

        env = hympo.envs.PendulumGears()
        agent = hympo.Agent.for_env(env, seed=1)
        threading.Timer(0.5, _thread.interrupt_main).start()  # SIGINT's effect, from another thread
        t = time.perf_counter()
        with self.assertRaises(KeyboardInterrupt):
            agent.train(env, steps=10_000_000, progress_seconds=0)
        self.assertLess(time.perf_counter() - t, 30.0)
        r = agent.train(env, steps=100, progress_seconds=0)  # still usable
        self.assertEqual(r.env_steps, 100)


if __name__ == "__main__":
    unittest.main()
