# SPDX-License-Identifier: Apache-2.0
"""The masked gearbox of tasks/classic/gearbox.hpp written in Python with gymnasium's API: a car
follows a target speed with a pedal in [-1, 1] and five gears; the engine stalls below 1000 rpm
and must stay under 6500, so info["action_mask"] lists the gears valid at the current speed
(SB3-contrib's convention). The action space is Tuple(Box(-1, 1, (1,)), Discrete(5)); with
`masked=False` no mask is given, and an invalid gear disengages and costs 0.5. `invalid_gears`
counts the invalid gears the agent chose."""
import math

import numpy as np

try:
    from gymnasium.spaces import Box, Discrete, Tuple
except ImportError:
    from gym_standins import Box, Discrete, Tuple

RATIO = (3.5, 2.1, 1.4, 1.0, 0.8)
FINAL, WHEEL, MASS, EFFICIENCY = 4.0, 0.3, 1200.0, 0.9
PEAK_TORQUE, PEAK_RPM, STALL_RPM, MAX_RPM = 200.0, 3500.0, 1000.0, 6500.0
DRAG, ROLLING, MAX_BRAKE, DT = 0.396, 0.012 * 1200.0 * 9.81, 8000.0, 0.1
STEPS, CHANGE_EVERY, MIN_TARGET, MAX_TARGET = 300, 60, 5.0, 35.0


def rpm(g, v):
    return v / WHEEL * RATIO[g] * FINAL * 60.0 / (2.0 * math.pi)


def valid(g, v):
    r = rpm(g, v)
    return r <= MAX_RPM and (r >= STALL_RPM or g == 0)


def torque(r):
    x = (r - PEAK_RPM) / PEAK_RPM
    return PEAK_TORQUE * max(0.0, 1.0 - x * x)


class Gearbox:
    def __init__(self, masked=True):
        self.masked = masked
        self.observation_space = Box(-10.0, 10.0, (4,))
        self.action_space = Tuple((Box(-1.0, 1.0, (1,)), Discrete(5)))
        self.invalid_gears = 0
        self.v = self.target = 0.0
        self.t = 0

    def mask(self):
        return np.array([valid(g, self.v) for g in range(5)], dtype=bool)

    def _obs(self):
        return np.array([self.v / 20.0, self.target / 20.0, (self.target - self.v) / 10.0,
                         1.0 - (self.t % CHANGE_EVERY) / CHANGE_EVERY])

    def _info(self):
        return {"action_mask": self.mask()} if self.masked else {}

    def reset(self, seed=None):
        self.rng = np.random.default_rng(seed)
        self.v, self.t = 0.0, 0
        self.target = float(self.rng.uniform(MIN_TARGET, MAX_TARGET))
        return self._obs(), self._info()

    def step(self, action):
        pedal, g = float(np.asarray(action[0]).reshape(-1)[0]), int(action[1])
        ok = valid(g, self.v)
        self.invalid_gears += 0 if ok else 1
        r = max(rpm(g, self.v), STALL_RPM)
        force = -DRAG * self.v * self.v - (ROLLING if self.v > 0 else 0.0)
        if pedal > 0 and ok:
            force += pedal * torque(r) * RATIO[g] * FINAL * EFFICIENCY / WHEEL
        if pedal < 0:
            force += pedal * MAX_BRAKE
        self.v = max(0.0, self.v + DT * force / MASS)
        r = r if ok else 0.0
        reward = -abs(self.target - self.v) / 10.0 - 0.1 * (r / MAX_RPM) ** 2 - (0.0 if ok else 0.5)
        self.t += 1
        if self.t % CHANGE_EVERY == 0:
            self.target = float(self.rng.uniform(MIN_TARGET, MAX_TARGET))
        return self._obs(), reward, False, self.t >= STEPS, self._info()


def scripted(env):
    """tasks/classic/gearbox.hpp's hand-written driver: the pedal proportional to the speed error
    (plus what holds the speed); while accelerating the valid gear of the most drive force, else
    the highest valid gear."""
    e = env.target - env.v
    best, top, most = 0, 0, -1.0
    for g in range(5):
        if not valid(g, env.v):
            continue
        top = g
        f = torque(max(rpm(g, env.v), STALL_RPM)) * RATIO[g]
        if f > most:
            most, best = f, g
    return np.array([min(1.0, max(-1.0, 0.3 * e + 0.15))]), best if e > 1.0 else top
