# SPDX-License-Identifier: Apache-2.0
"""Any gymnasium action space, with no rebuild: hympo.Agent(observation_space, action_space)
reads Box, Discrete, MultiDiscrete, Tuple, Dict and OneOf, trains on the run-time-sized space
when the module did not compile that shape, and sends actions back in the space's structure.
The spaces are minimal stand-ins with gymnasium's attributes (gymnasium's own are used when it
is installed)."""
import os
import tempfile
import unittest

import numpy as np

import hympo
from tiny_config import tiny_config
from gym_standins import Box, Dict, Discrete, MultiDiscrete, OneOf, Tuple

try:
    import gymnasium.spaces as gs  # noqa: F401

    HAVE_GYM = True
except ImportError:
    HAVE_GYM = False


def tiny():
    return tiny_config(width=16, batch=16, warmup=100)


class Reach:
    """A point in `dims` dimensions pushed by the continuous action, its gain picked by a
    categorical (a gripper-like choice); the env checks every action it receives against its
    declared space, and keeps them."""

    def __init__(self, action_space, unpack, dims):
        self.observation_space = Box(-10, 10, (dims,))
        self.action_space = action_space
        self.unpack, self.dims = unpack, dims
        self.actions = []

    def reset(self, seed=None):
        self.rng = np.random.default_rng(seed)
        self.x = self.rng.uniform(-1, 1, self.dims)
        self.t = 0
        return self.x.copy(), {}

    def step(self, action):
        self.actions.append(action)
        push, gain = self.unpack(action)
        self.x = self.x + 0.1 * (0.5 + gain) * np.asarray(push)
        self.t += 1
        return self.x.copy(), -float(np.abs(self.x).sum()), False, self.t >= 20, {}


class Gripper:
    """Each step a target in [-1, 1]^6: reward -|v - target / 2|^2, and +1 when the gripper
    choice is 1 exactly when target[0] > 0; 10 steps an episode. Keeps every action."""

    def __init__(self):
        self.observation_space = Box(-1, 1, (6,))
        self.action_space = Tuple(Box(-0.5, 0.5, (6,)), Discrete(2))
        self.actions = []

    def reset(self, seed=None):
        self.rng = np.random.default_rng(seed)
        self.t = 0
        self.target = self.rng.uniform(-1, 1, 6)
        return self.target.copy(), {}

    def step(self, action):
        self.actions.append(action)
        v, g = action
        r = -float(np.sum((np.asarray(v) - 0.5 * self.target) ** 2)) + (1.0 if g == int(self.target[0] > 0) else 0.0)
        self.t += 1
        self.target = self.rng.uniform(-1, 1, 6)
        return self.target.copy(), r, False, self.t >= 10, {}


class AnySpaceTest(unittest.TestCase):
    def test_tuple_box6_discrete2_trains_without_a_rebuild(self):
        # The user: 6 joint velocities and a gripper, a shape the module did not compile.
        self.assertNotIn((6, [2]), [tuple(s) for s in hympo.supported_spaces()])
        env, eval_env = Gripper(), Gripper()
        cfg = tiny()
        cfg.batch_size, cfg.warmup_steps = 32, 200
        cfg.policy.hidden = cfg.critic.hidden = [32, 32]
        agent = hympo.Agent(env.observation_space, env.action_space, config=cfg, seed=1)
        self.assertEqual(agent.space, "c6;d2")
        before = agent.evaluate(eval_env, episodes=20)
        r = agent.train(env, 2000, progress_seconds=0)
        self.assertEqual(r.env_steps, 2000)
        self.assertGreater(r.learner_steps, 1000)
        after = agent.evaluate(eval_env, episodes=20)
        # Every action the env saw was in its space's structure and bounds.
        for v, g in env.actions:
            self.assertEqual(np.shape(v), (6,))
            self.assertTrue(np.all(np.abs(v) <= 0.5))
            self.assertIn(g, (0, 1))
        # Learning, not only running: a return of 10 is the most (push = target / 2, gripper
        # right every step); a constant gripper is right half the time (5 of 10), so above 6 the
        # gripper follows the target. Seeds 1-3 reached 7.25 / 7.41 / 6.80 here (from -0.41 /
        # 2.50 / -1.98 before training).
        self.assertGreater(after, 6.0)
        self.assertGreater(after, before + 3)

    def test_dict_actions_come_back_by_key(self):
        def unpack(a):
            self.assertEqual(sorted(a.keys()), ["arm", "gripper"])
            self.assertEqual(np.shape(a["arm"]), (3,))
            return a["arm"], a["gripper"]

        env = Reach(Dict(arm=Box(-1, 1, (3,)), gripper=Discrete(3)), unpack, 3)
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=1)
        self.assertEqual(agent.space, "c3;d3")
        agent.train(env, 300, progress_seconds=0)
        self.assertEqual(len(env.actions), 300)

    def test_one_of_is_a_choice_of_branch_and_its_parameters(self):
        # A PAMDP: move(2 parameters), turn(1 parameter) or pick one of 4 grasps.
        seen = set()

        def unpack(a):
            branch, value = a
            seen.add(branch)
            if branch == 0:
                self.assertEqual(np.shape(value), (2,))
                return value, 0
            if branch == 1:
                self.assertEqual(np.shape(value), (1,))
                self.assertTrue(-3 <= value[0] <= 3)
                return np.array([value[0], 0.0]), 0
            self.assertEqual(branch, 2)
            self.assertIn(value, range(4))
            return np.zeros(2), 1

        env = Reach(OneOf(Box(-1, 1, (2,)), Box(-3, 3, (1,)), Discrete(4)), unpack, 2)
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=2)
        # The branch choice first, then each branch's parameters: c3;d3,4.
        self.assertEqual(agent.space, "c3;d3,4")
        agent.train(env, 400, progress_seconds=0)
        self.assertEqual(seen, {0, 1, 2})

    def test_hard_move_10_space_trains(self):
        # Hard Move(10): ten on/off actuators and one magnitude.
        def unpack(a):
            on, mag = a
            self.assertEqual(np.shape(on), (10,))
            return np.full(2, mag[0] * np.mean(on)), 0

        env = Reach(Tuple(MultiDiscrete([2] * 10), Box(-1, 1, (1,))), unpack, 2)
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=1)
        self.assertEqual(agent.space, "c1;d2,2,2,2,2,2,2,2,2,2")
        r = agent.train(env, 300, progress_seconds=0)
        self.assertGreater(r.learner_steps, 0)

    def test_save_load_and_policy_file_of_a_run_time_space(self):
        def unpack(a):
            return a[0], a[1]

        space = Tuple(Box(-1, 1, (5,)), Discrete(3))
        env = Reach(space, unpack, 5)
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=4)
        agent.train(env, 400, progress_seconds=0)
        obs = np.linspace(-0.5, 0.5, 5)
        with tempfile.TemporaryDirectory() as d:
            ck, pol = os.path.join(d, "a.ckpt"), os.path.join(d, "a.policy")
            agent.save(ck)
            agent.export_policy(pol)
            back = hympo.Agent.load(ck)
            self.assertEqual(back.space, "c5;d3")
            runner = hympo.PolicyRunner(pol)
            self.assertEqual(runner.space, "c5;d3")
            for a, b in ((agent.act(obs), back.act(obs)), (agent.act(obs), runner.act(obs))):
                np.testing.assert_array_equal(a[0], b[0])
                np.testing.assert_array_equal(a[1], b[1])
            # The resumed agent goes on exactly as the one that was never stopped.
            env2 = Reach(space, unpack, 5)
            agent.train(env, 200, progress_seconds=0)
            back.train(env2, 200, progress_seconds=0)
            np.testing.assert_array_equal(agent.act(obs)[0], back.act(obs)[0])

    def test_act_with_a_mask_picks_valid_choices_only(self):
        env = Reach(Tuple(Box(-1, 1, (2,)), Discrete(3), Discrete(2)), lambda a: (a[0], a[1]), 2)
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=5)
        agent.train(env, 300, progress_seconds=0)
        obs = np.array([0.2, -0.4])
        _, d = agent.act(obs)
        # Mask the mode's choice of dimension 0 (logits: 3 of dimension 0, then 2 of dimension 1).
        mask = np.ones(5, dtype=np.int64)
        mask[d[0]] = 0
        _, dm = agent.act(obs, mask=mask)
        self.assertNotEqual(dm[0], d[0])
        # A batch with one mask per observation, and the policy file's runner the same.
        only_last = np.array([[0, 0, 1, 1, 1], [1, 0, 0, 0, 1]])
        _, db = agent.act(np.stack([obs, obs]), mask=only_last)
        np.testing.assert_array_equal(db[:, 0], [2, 0])
        self.assertEqual(db[1, 1], 1)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "p.policy")
            agent.export_policy(path)
            _, dr = hympo.PolicyRunner(path).act(np.stack([obs, obs]), mask=only_last)
            np.testing.assert_array_equal(dr, db)
        with self.assertRaisesRegex(RuntimeError, "categorical dimension 1"):
            agent.act(obs, mask=[1, 1, 1, 0, 0])
        with self.assertRaisesRegex(ValueError, r"shape \(5,\)"):
            agent.act(obs, mask=[1, 1, 1])

    def test_bad_spaces_are_refused_naming_what_is_wrong(self):
        with self.assertRaisesRegex(ValueError, r"finite bounds"):
            hympo.Agent(Box(-1, 1, (2,)), Box(-np.inf, np.inf, (2,)))
        with self.assertRaisesRegex(ValueError, r"Discrete\(1\)"):
            hympo.Agent(Box(-1, 1, (2,)), Tuple(Box(-1, 1, (2,)), Discrete(1)))
        with self.assertRaisesRegex(TypeError, r"not an action space"):
            hympo.Agent(Box(-1, 1, (2,)), object())

    @unittest.skipUnless(HAVE_GYM, "gymnasium is not installed")
    def test_real_gymnasium_spaces(self):
        import gymnasium.spaces as gs

        env = Reach(gs.Tuple((gs.Box(-1, 1, (4,)), gs.Discrete(2))), lambda a: (a[0], a[1]), 4)
        env.observation_space = gs.Box(-10, 10, (4,))
        agent = hympo.Agent(env.observation_space, env.action_space, config=tiny(), seed=1)
        self.assertEqual(agent.space, "c4;d2")
        agent.train(env, 300, progress_seconds=0)


if __name__ == "__main__":
    unittest.main()
