# SPDX-License-Identifier: Apache-2.0
"""A pure-Python pendulum swing-up with the hybrid gears action (gym Pendulum-v1 dynamics),
written against gymnasium's API without importing it: reset(seed) -> (obs, info),
step((continuous, discrete)) -> (obs, reward, terminated, truncated, info).
The action: a command in [-1, 1] and a torque range (0: +-0.5 N m, 1: +-2 N m)."""
import math

import numpy as np


class PendulumGears:
    max_speed, max_torque, dt, g, m, l = 8.0, 2.0, 0.05, 10.0, 1.0, 1.0
    episode_steps = 200
    ranges = (0.5, 2.0)

    def __init__(self):
        self.rng = np.random.default_rng(0)
        self.theta = self.theta_dot = 0.0
        self.t = 0

    def _obs(self):
        return np.array([math.cos(self.theta), math.sin(self.theta), self.theta_dot])

    def reset(self, seed=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.theta = self.rng.uniform(-math.pi, math.pi)
        self.theta_dot = self.rng.uniform(-1.0, 1.0)
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        cont, disc = action
        u = min(max(self.ranges[int(disc[0])] * float(cont[0]), -self.max_torque), self.max_torque)
        th = (self.theta + math.pi) % (2 * math.pi) - math.pi
        cost = th * th + 0.1 * self.theta_dot * self.theta_dot + 0.001 * u * u
        acc = 3 * self.g / (2 * self.l) * math.sin(self.theta) + 3.0 / (self.m * self.l * self.l) * u
        self.theta_dot = min(max(self.theta_dot + acc * self.dt, -self.max_speed), self.max_speed)
        self.theta += self.theta_dot * self.dt
        self.t += 1
        return self._obs(), -cost, False, self.t >= self.episode_steps, {}
