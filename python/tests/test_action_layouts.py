# SPDX-License-Identifier: Apache-2.0
"""Environments that declare gymnasium-style action spaces get their actions in that layout:
Box, Discrete, a Tuple or Dict of them, and the parameterised Tuple(Discrete(K), Tuple(Box...)).
The spaces are duck-typed (n / shape, low, high / spaces), so gymnasium is not needed."""
import unittest

import numpy as np

import hympo
from gym_standins import Box, Dict, Discrete, Tuple


class Recorder:
    """Two-dim observation, 5-step episodes; keeps every action it receives."""

    def __init__(self, action_space):
        self.action_space = action_space
        self.actions = []
        self.t = 0

    def reset(self, seed=None):
        self.t = 0
        return np.zeros(2), {}

    def step(self, action):
        self.actions.append(action)
        self.t += 1
        return np.array([0.1 * self.t, 0.0]), 0.0, False, self.t >= 5, {}


def evaluate(env, continuous, choices):
    agent = hympo.Agent(obs_dims=2, continuous=continuous, choices=choices, seed=1)
    agent.evaluate(env, episodes=1)
    return env.actions


class LayoutTest(unittest.TestCase):
    def test_tuple_in_the_spaces_order(self):
        acts = evaluate(Recorder(Tuple(Discrete(2), Box(-1, 1, (1,)))), 1, [2])
        self.assertEqual(len(acts), 5)
        k, x = acts[0]
        self.assertIsInstance(k, int)
        self.assertIn(k, (0, 1))
        self.assertEqual(x.shape, (1,))

    def test_dict_by_key_and_discrete_start(self):
        acts = evaluate(Recorder(Dict(gear=Discrete(2, start=1), torque=Box(-1, 1, (1,)))), 1, [2])
        a = acts[0]
        self.assertEqual(list(a.keys()), ["gear", "torque"])
        self.assertIn(a["gear"], (1, 2))  # Discrete(2, start=1)
        self.assertEqual(a["torque"].shape, (1,))

    def test_parameterised_action(self):
        # Tuple(Discrete(K), Tuple(Box, ...)): the choice, then every Box from hympo's continuous
        # dims in order (Platform's would be continuous=3, choices=[3]; this module's tests are
        # built with continuous=1, choices=[2]).
        acts = evaluate(Recorder(Tuple(Discrete(2), Tuple(Box(0, 1, (1,))))), 1, [2])
        k, params = acts[0]
        self.assertIn(k, (0, 1))
        self.assertIsInstance(params, tuple)
        self.assertEqual(len(params), 1)
        self.assertEqual(params[0].shape, (1,))

    def test_box_and_discrete_alone(self):
        acts = evaluate(Recorder(Box(-1, 1, (2,))), 2, [])
        self.assertIsInstance(acts[0], np.ndarray)
        self.assertEqual(acts[0].shape, (2,))
        acts = evaluate(Recorder(Discrete(3)), 0, [3])
        self.assertIsInstance(acts[0], int)

    def test_no_action_space_gives_the_pair(self):
        env = Recorder(None)
        del env.action_space
        cont, disc = evaluate(env, 1, [2])[0]
        self.assertEqual((cont.shape, disc.shape), ((1,), (1,)))

    def test_a_layout_that_does_not_match_the_agent_says_what_it_needs(self):
        env = Recorder(Tuple(Discrete(3), Box(-1, 1, (2,))))
        with self.assertRaisesRegex(ValueError, r"action_space Tuple\(Discrete\(3\), Box\(2\)\) needs an agent with "
                                                r"continuous=2, choices=\[3\]; this agent has continuous=1, choices=\[2\]"):
            evaluate(env, 1, [2])

    def test_an_unknown_element_is_named(self):
        env = Recorder(Tuple(Discrete(2), "not a space"))
        with self.assertRaisesRegex(ValueError, "is not a layout hympo maps"):
            evaluate(env, 1, [2])


if __name__ == "__main__":
    unittest.main()
