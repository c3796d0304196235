# SPDX-License-Identifier: Apache-2.0
"""Issue 17's acceptance: Hybrid MPO from Python solves a pure-Python environment. The numpy
pendulum with the hybrid gears action (pendulum_env.py) reaches a mean return of at least -200
over 50 evaluation episodes within 30,000 env steps, on each of seeds 1, 2 and 3, with
hympo_pendulum's configuration (AgentConfig.small() at batch 32). The test trains half that
budget, 15,000 env steps, to keep CI short: a stricter check of the same claim (on the 2-core
development machine these seeds score -146.9 / -156.5 / -147.2, 7 s each). docs/python.md reports the 30,000-step runs with their wall times. The
untrained agents of these seeds score -1213, -1258 and -1176 over the same 50 episodes."""
import time
import unittest

import hympo
from pendulum_env import PendulumGears


class SolveTest(unittest.TestCase):
    def test_the_python_pendulum_is_solved_within_15k_steps_on_three_seeds(self):
        cfg = hympo.AgentConfig.small()
        cfg.batch_size = 32
        for seed in (1, 2, 3):
            with self.subTest(seed=seed):
                t = time.perf_counter()
                agent = hympo.Agent(obs_dims=3, continuous=1, choices=[2], low=[-1.0], high=[1.0], config=cfg,
                                    seed=seed)
                r = agent.train(PendulumGears(), steps=15000, progress_seconds=0)
                self.assertEqual(r.env_steps, 15000)
                ret = agent.evaluate(PendulumGears(), episodes=50)
                print(f"seed {seed}: eval return {ret:.1f} over 50 episodes, {r.learner_steps} updates, "
                      f"{time.perf_counter() - t:.1f} s", flush=True)
                self.assertGreaterEqual(ret, -200.0)


if __name__ == "__main__":
    unittest.main()
