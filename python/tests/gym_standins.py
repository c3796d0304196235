# SPDX-License-Identifier: Apache-2.0
"""Minimal stand-ins for gymnasium's spaces, with the attributes hympo reads (duck-typed): the
Python tests run without gymnasium installed."""
import numpy as np


class Discrete:
    def __init__(self, n, start=0):
        self.n, self.start = n, start


class MultiDiscrete:
    def __init__(self, nvec):
        self.nvec = np.asarray(nvec, dtype=np.int64)


class Box:
    def __init__(self, low, high, shape):
        self.low = np.broadcast_to(np.asarray(low, dtype=np.float64), shape)
        self.high = np.broadcast_to(np.asarray(high, dtype=np.float64), shape)
        self.shape = shape


class Tuple:
    def __init__(self, *spaces):
        if len(spaces) == 1 and isinstance(spaces[0], (tuple, list)):  # gymnasium's Tuple((a, b))
            spaces = spaces[0]
        self.spaces = tuple(spaces)


class Dict:
    def __init__(self, **spaces):
        self.spaces = dict(spaces)


class OneOf:
    def __init__(self, *spaces):
        self.spaces = tuple(spaces)
