#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Hybrid MPO from Python on a pure-Python pendulum (python/tests/pendulum_env.py: gym
Pendulum-v1 dynamics, a torque command and a discrete torque range), with the C++ program's
configuration (hympo_pendulum: AgentConfig.small() at batch 32). Progress on stderr; the last
stdout line is one JSON object (eval_return, env_steps, learner_steps, wall_s, ...).

  PYTHONPATH=build/python:python/tests python3 python/examples/pendulum.py --seed 1
"""
import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
import hympo  # noqa: E402
from pendulum_env import PendulumGears  # noqa: E402


def apply_config(cfg, d, prefix=""):
    """Sets every key of d (nested objects or dotted keys) on cfg; unknown keys raise."""
    for key, value in d.items():
        name = prefix + key
        if isinstance(value, dict):
            apply_config(cfg, value, name + ".")
            continue
        *groups, field = name.split(".")
        target = cfg
        for g in groups:
            target = getattr(target, g)
        setattr(target, field, value)


def evaluate_policy(path, seed, episodes):
    """Mean return of an exported policy over `episodes` episodes (seeds seed*1000 + i)."""
    runner = hympo.PolicyRunner(path)
    env, total = PendulumGears(), 0.0
    for i in range(episodes):
        obs, _ = env.reset(seed=seed * 1000 + i)
        while True:
            obs, r, term, trunc, _ = env.step(runner.act(obs))
            total += r
            if term or trunc:
                break
    return {"example": "python-pendulum", "policy": path, "eval_return": total / episodes, "eval_episodes": episodes}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--steps", type=int, default=30000)
    p.add_argument("--eval-episodes", type=int, default=50)
    p.add_argument("--eval-every", type=int, default=1000)
    p.add_argument("--quick", action="store_true", help="15000 steps, 20 evaluation episodes")
    p.add_argument("--out", default="", help="directory for curve.csv and policy.hympo")
    p.add_argument("--config", default="", help="JSON file of AgentConfig fields (nested or dotted keys)")
    p.add_argument("--evaluate", default="", help="evaluate this policy file (export_policy's) and stop")
    a = p.parse_args()
    if a.quick:
        a.steps, a.eval_episodes = 15000, 20
    if a.evaluate:
        print(json.dumps(evaluate_policy(a.evaluate, a.seed, a.eval_episodes)))
        return
    cfg = hympo.AgentConfig.small()
    cfg.batch_size = 32
    if a.config:
        with open(a.config) as f:
            apply_config(cfg, json.load(f))
    agent = hympo.Agent(obs_dims=3, continuous=1, choices=[2], low=[-1.0], high=[1.0], config=cfg, seed=a.seed,
                        name="pendulum-gears (Python)")
    csv = ""
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        csv = os.path.join(a.out, "curve.csv")
    t0 = time.perf_counter()
    r = agent.train(PendulumGears(), steps=a.steps, eval_env=PendulumGears(), eval_every=a.eval_every,
                    eval_episodes=10, csv_path=csv)
    first_steps = next((s for s, ret in r.evals if ret >= -200), None)
    eval_return = agent.evaluate(PendulumGears(), episodes=a.eval_episodes)
    if a.out:
        agent.export_policy(os.path.join(a.out, "policy.hympo"))
    wall = time.perf_counter() - t0
    # hympo's cost per step around a Python environment: acting (the C++ policy) plus the
    # calls into Python, against the environment's own step time.
    env = PendulumGears()
    env.reset(seed=0)
    act = (np.array([0.5]), np.array([1]))
    n = 4000
    t = time.perf_counter()
    for i in range(n):
        if env.step(act)[3]:
            env.reset()
    env_us = (time.perf_counter() - t) / n * 1e6
    t = time.perf_counter()
    agent.evaluate(PendulumGears(), episodes=n // 200)
    loop_us = (time.perf_counter() - t) / n * 1e6
    print(json.dumps({"example": "python-pendulum", "seed": a.seed, "eval_return": eval_return,
                      "eval_episodes": a.eval_episodes, "env_steps": r.env_steps,
                      "learner_steps": r.learner_steps, "episodes": r.episodes, "train_wall_s": r.wall_s,
                      "wall_s": wall, "first_env_steps_to_threshold": first_steps,
                      "env_step_us": env_us, "eval_step_us": loop_us, "overhead_us": loop_us - env_us}))


if __name__ == "__main__":
    main()
