# SPDX-License-Identifier: Apache-2.0
"""Action masks from a Python environment, in SB3-contrib's convention: info["action_mask"] from
reset() and step(), or an action_masks() method; flat (one entry per choice of every categorical
dimension) or in the action space's structure (gymnasium's space.sample(mask=...)). Training and
evaluation never send a masked choice to the environment, the agent learns the best valid arm,
and a mask of the wrong size is an error naming the sizes. The spaces are minimal stand-ins with
gymnasium's attributes."""
import unittest

import numpy as np

import hympo
from tiny_config import tiny_config
from gym_standins import Box, Dict, Discrete, MultiDiscrete, Tuple


def tiny():
    return tiny_config(width=32, batch=32, warmup=200)


class MaskedArms:
    """Four arms worth 0.1, 0.4, 0.7 and 1.0 and a small cost on a continuous command; two states,
    observed one-hot and drawn each step. State 0 masks arm 0, state 1 arm 3 (the best), so the
    best valid arms are 3 and 2. Episodes of 5 steps. `how` is where the mask comes from:
    "info" (flat, in info["action_mask"]), "method" (action_masks()), "tuple" (a structured
    mask for Tuple(Box(1), Discrete(4)))."""

    def __init__(self, how="info", bad_size=False):
        self.how, self.bad_size = how, bad_size
        self.observation_space = Box(0, 1, (2,))
        self.action_space = Tuple(Box(-1, 1, (1,)), Discrete(4))
        self.violations = 0
        self.steps = 0

    @staticmethod
    def mask_of(state):
        m = np.ones(4, dtype=bool)
        m[0 if state == 0 else 3] = False
        return m

    def _out(self):
        self.state = int(self.rng.integers(2))
        obs = np.zeros(2)
        obs[self.state] = 1.0
        info = {}
        m = self.mask_of(self.state)
        if self.bad_size:
            m = m[:3]
        if self.how == "info":
            info["action_mask"] = m
        elif self.how == "tuple":
            info["action_mask"] = (None, m)
        return obs, info

    def action_masks(self):
        return self.mask_of(self.state) if self.how == "method" else np.ones(4, dtype=bool)

    def reset(self, seed=None):
        self.rng = np.random.default_rng(seed)
        self.t = 0
        return self._out()

    def step(self, action):
        command, arm = action
        if not self.mask_of(self.state)[arm]:
            self.violations += 1
        self.steps += 1
        self.t += 1
        reward = 0.1 + 0.3 * arm - 0.05 * float(command[0]) ** 2
        obs, info = self._out()
        return obs, reward, False, self.t >= 5, info


class MaskTest(unittest.TestCase):
    def check_learns(self, how):
        env, ev = MaskedArms(how), MaskedArms(how)
        agent = hympo.Agent(env.observation_space, env.action_space, tiny(), seed=3)
        agent.train(env, 2500, progress_seconds=0)
        self.assertEqual(env.steps, 2500)
        self.assertEqual(env.violations, 0)
        agent.evaluate(ev, 10)
        self.assertEqual(ev.steps, 50)
        self.assertEqual(ev.violations, 0)
        # The best valid arm in each state, given that state's mask.
        _, d0 = agent.act(np.array([1.0, 0.0]), mask=MaskedArms.mask_of(0))
        _, d1 = agent.act(np.array([0.0, 1.0]), mask=MaskedArms.mask_of(1))
        self.assertEqual(int(d0[0]), 3)
        self.assertEqual(int(d1[0]), 2)

    def test_info_action_mask_is_honoured_and_the_best_valid_arm_learned(self):
        self.check_learns("info")

    def test_action_masks_method_is_honoured(self):
        self.check_learns("method")

    def test_structured_mask_of_a_tuple_space(self):
        self.check_learns("tuple")

    def test_a_mask_of_the_wrong_size_names_the_sizes(self):
        env = MaskedArms("info", bad_size=True)
        agent = hympo.Agent(env.observation_space, env.action_space, tiny(), seed=3)
        with self.assertRaises(hympo.EnvironmentError) as c:
            agent.train(env, 50, progress_seconds=0)
        self.assertIn("the action mask has 3 entries", str(c.exception))
        self.assertIn("choices are 4 = 4", str(c.exception))

    def test_dict_and_multi_discrete_masks_map_to_the_flat_layout(self):
        # Dict(gear: Discrete(3), force: Box(1), valves: MultiDiscrete([2, 2])): the gear's 3
        # choices, then the valves' 2 + 2. Gear 0 and valve 1's choice 1 are masked.
        class Valves:
            def __init__(self):
                self.observation_space = Box(-1, 1, (2,))
                self.action_space = Dict(gear=Discrete(3), force=Box(-1, 1, (1,)), valves=MultiDiscrete([2, 2]))
                self.seen = []

            def reset(self, seed=None):
                self.t = 0
                return np.zeros(2), {"action_mask": self.mask()}

            @staticmethod
            def mask():
                return {"gear": np.array([0, 1, 1]), "valves": (np.array([1, 1]), np.array([1, 0]))}

            def step(self, action):
                self.seen.append((int(action["gear"]), [int(v) for v in action["valves"]]))
                self.t += 1
                return np.zeros(2), float(action["gear"]), False, self.t >= 10, {"action_mask": self.mask()}

        env = Valves()
        agent = hympo.Agent(env.observation_space, env.action_space, tiny(), seed=5)
        agent.train(env, 400, progress_seconds=0)
        self.assertEqual(len(env.seen), 400)
        self.assertTrue(all(g != 0 for g, _ in env.seen))
        self.assertTrue(all(v[1] == 0 for _, v in env.seen))
        self.assertTrue(any(v[0] == 1 for _, v in env.seen))  # an unmasked choice still occurs


if __name__ == "__main__":
    unittest.main()
