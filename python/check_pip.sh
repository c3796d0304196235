#!/usr/bin/env bash
# The packaging test: `pip install --no-build-isolation .` of the source tree SRC into a fresh
# venv (system site packages for numpy), offline (--no-index), then the installed module
# imports, trains a few steps on its C++ pendulum, reports its spaces and has the task
# environments (the lander, peg-in-hole) that pkg-config found the engines of. Built with one
# action space at -O0 (setup.py's HYMPO_PYTHON_SPACES / HYMPO_OPT) to keep CI short; the
# default registry's build is the same code with more spaces. Then a second install from the
# same tree with another HYMPO_PYTHON_SPACES must install that module, not the first build
# (setuptools' in-tree build/ once reused a stale module: the new space was "not in this module").
# SPDX-License-Identifier: Apache-2.0
set -euo pipefail
src="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# pip builds in a copy, so the test never writes into the source tree.
cp -r "$src/setup.py" "$src/CMakeLists.txt" "$src/cmake" "$src/src" "$src/include" "$src/tasks" "$src/python" \
  "$src/LICENSE" "$work/"
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
HYMPO_PYTHON_SPACES="1,2" HYMPO_OPT="-O0" HYMPO_NATIVE=0 \
  "$work/venv/bin/pip" install --no-build-isolation --no-index --disable-pip-version-check -q "$work"
cd "$work/venv"
"$work/venv/bin/python" - <<'PY'
import hympo
print("installed at", hympo.__file__)
assert hympo.supported_spaces() == [(1, [2])], hympo.supported_spaces()
# The task environments come with the engines pkg-config finds (scripts/test installs both).
obs, _ = hympo.envs.PegInHole().reset(seed=1)
assert obs.shape == (12,), obs.shape
obs, _ = hympo.envs.LunarLander().reset(seed=1)
assert obs.shape == (8,), obs.shape
env = hympo.envs.PendulumGears()
cfg = hympo.AgentConfig.small()
cfg.batch_size = 16
cfg.warmup_steps = 50
cfg.policy.hidden = [16]
cfg.critic.hidden = [16]
agent = hympo.Agent.for_env(env, cfg, 1)
r = agent.train(env, steps=100, progress_seconds=0)
assert r.env_steps == 100, r
print("pip-installed hympo trains:", r)
# A space the module did not compile (6 joint velocities and a gripper): no rebuild needed.
import numpy as np
class Arm:
    def reset(self, seed=None):
        self.t = 0
        return np.zeros(6), {}
    def step(self, action):
        v, g = action
        assert np.shape(v) == (6,) and g in (0, 1), action
        self.t += 1
        return np.full(6, 0.1 * self.t), -float(np.sum(np.square(v))), False, self.t >= 10, {}
agent = hympo.Agent(obs_dims=6, continuous=6, choices=[2], config=cfg, seed=1)
r = agent.train(Arm(), steps=100, progress_seconds=0)
assert agent.space == "c6;d2" and r.env_steps == 100, (agent.space, r)
print("a space the module did not compile trains:", agent.space)
PY
# The second install: same tree (and its build/ directory), another space.
HYMPO_PYTHON_SPACES="0,3" HYMPO_OPT="-O0" HYMPO_NATIVE=0 HYMPO_PYTHON_ENVS=0 \
  "$work/venv/bin/pip" install --no-build-isolation --no-index --disable-pip-version-check -q "$work"
"$work/venv/bin/python" - <<'PY'
import hympo
assert hympo.supported_spaces() == [(0, [3])], hympo.supported_spaces()
assert not hasattr(hympo.envs, "PegInHole"), "HYMPO_PYTHON_ENVS=0 left the engine environments in"
agent = hympo.Agent(obs_dims=2, choices=[3])
print("second install, another space:", hympo.supported_spaces(), agent.space)
PY
