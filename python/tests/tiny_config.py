# SPDX-License-Identifier: Apache-2.0
"""The small agent configuration the Python tests train with: AgentConfig.small() with narrow
networks, a small batch and a short warm-up, so that a test learns in seconds."""
import hympo


def tiny_config(width, batch, warmup):
    """Two hidden layers of `width` for the policy and the critic, `batch` sequences per step,
    `warmup` env steps before the first learner step."""
    cfg = hympo.AgentConfig.small()
    cfg.batch_size = batch
    cfg.warmup_steps = warmup
    cfg.policy.hidden = [width, width]
    cfg.critic.hidden = [width, width]
    return cfg
