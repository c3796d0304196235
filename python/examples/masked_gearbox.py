#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Action masks from Python: hympo learns to drive the masked gearbox (python/tests/gearbox_env.py,
the car of tasks/classic/gearbox.hpp in Python), whose environment says in info["action_mask"]
which of the five gears the speed allows. The agent is built from the environment's gymnasium
spaces and never sends a masked gear, in training or evaluation. Progress on stderr; the last
stdout line is one JSON object (eval_return, env_steps, learner_steps, wall_s, invalid gears).

  PYTHONPATH=build/python:python/tests python3 python/examples/masked_gearbox.py --seed 1
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
import numpy as np  # noqa: E402

import hympo  # noqa: E402
from gearbox_env import Gearbox, scripted  # noqa: E402


def evaluate(act, episodes, seed):
    """Mean return of act(obs, mask, env) over `episodes` episodes, and the invalid gears chosen."""
    env, total = Gearbox(), 0.0
    for i in range(episodes):
        obs, info = env.reset(seed=seed * 1000 + i)
        while True:
            c, d = act(obs, info["action_mask"], env)
            obs, r, term, trunc, info = env.step((c, int(np.asarray(d).reshape(-1)[0])))
            total += r
            if term or trunc:
                break
    return total / episodes, env.invalid_gears


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--steps", type=int, default=60000)
    p.add_argument("--quick", action="store_true", help="3000 steps")
    p.add_argument("--out", default="", help="directory for curve.csv and gearbox.policy")
    p.add_argument("--evaluate", default="", help="evaluate this policy file and stop")
    a = p.parse_args()
    if a.quick:
        a.steps = 3000
    if a.evaluate:
        runner = hympo.PolicyRunner(a.evaluate)
        ret, invalid = evaluate(lambda o, m, e: runner.act(o, mask=m), 20, a.seed)
        scripted_return, _ = evaluate(lambda o, m, e: scripted(e), 20, a.seed)
        print(json.dumps({"example": "python-masked-gearbox", "policy": a.evaluate, "eval_return": ret,
                          "invalid_gears_eval": invalid, "scripted_return": scripted_return}))
        return
    cfg = hympo.AgentConfig.small()
    cfg.warmup_steps = 1000
    env = Gearbox()
    agent = hympo.Agent(env.observation_space, env.action_space, cfg, seed=a.seed, name="gearbox (Python)")
    csv = ""
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        csv = os.path.join(a.out, "curve.csv")
    t0 = time.perf_counter()
    r = agent.train(env, steps=a.steps, eval_env=Gearbox(), eval_every=max(a.steps // 6, 1), eval_episodes=5,
                    csv_path=csv)
    ret, invalid_eval = evaluate(lambda o, m, e: agent.act(o, mask=m), 20, a.seed)
    scripted_return, _ = evaluate(lambda o, m, e: scripted(e), 20, a.seed)
    if a.out:
        agent.export_policy(os.path.join(a.out, "gearbox.policy"))
    print(json.dumps({"example": "python-masked-gearbox", "seed": a.seed, "eval_return": ret,
                      "env_steps": r.env_steps, "learner_steps": r.learner_steps,
                      "wall_s": time.perf_counter() - t0, "invalid_gears_train": env.invalid_gears,
                      "invalid_gears_eval": invalid_eval, "scripted_return": scripted_return}))


if __name__ == "__main__":
    main()
