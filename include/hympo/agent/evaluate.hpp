/// @file evaluate.hpp
/// The policy mode (Gaussian mean, categorical argmax) of the latest policy: one action
/// (`act_mode`) and the mean return over whole episodes (`evaluate_policy`), on the agent's
/// own evaluation random stream, so that evaluating never changes training.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "hympo/agent/core.hpp"
#include "hympo/core/error.hpp"
#include "hympo/env/env.hpp"

namespace hympo {

/// The policy mode at one observation, clipped to the bounds; allocation-free. A NaN or
/// infinite observation entry raises EnvironmentError, a non-finite action NumericalError.
/// `mask` (one entry per logit, 1 valid; empty: all valid): the mode among the valid choices.
template <class Env, class Obs, class Mask = ActionMask>
Action<typename Env::action_space, Scalar> act_mode(AgentCore<Env>& a, const Obs& observation,
                                                    const Mask& mask = Mask()) {
  load_observation(a.spec, "Agent::act", observation, a.obs);
  if (a.normalizing()) a.act_norm.apply(a.obs);
  a.act_policy.forward(a.obs, a.act_dist);
  a.act_dist.check_logits(a.spec.name, "Agent::act");
  a.act_dist.mask(mask, "Agent::act");
  a.act_dist.mode(a.act_batch);
  Action<typename Env::action_space, Scalar> act = a.act_batch.get(0);
  clip_to_bounds(a.spec, act, "Agent::act");
  return act;
}

/// Mean return over `episodes` episodes, each action the mode among the choices the time
/// step's action_mask allows; an aborted episode (EpisodeAborted) is not counted
/// and is run again, HardwareError after 10 in a row.
template <class Env>
double evaluate_policy(AgentCore<Env>& a, Env& env, int episodes) {
  if (episodes < 1) throw ConfigError("Agent::evaluate: episodes = " + std::to_string(episodes) + "; allowed >= 1");
  a.refresh_eval_policy();
  double total = 0;
  AbortGuard guard;
  for (int e = 0; e < episodes;) {
    try {
      double ret = 0;
      TimeStep ts = env.reset(a.eval_rng);
      validate_timestep(a.spec, ts, 0, true);
      validate_action_mask(a.spec, a.act_policy.shape().choice_list(), ts, 0);
      std::int64_t t = 0;
      while (!ts.last()) {
        const auto act = act_mode(a, ts.observation, ts.action_mask);
        ts = env.step(act);
        validate_timestep(a.spec, ts, ++t, false);
        validate_action_mask(a.spec, a.act_policy.shape().choice_list(), ts, t);
        ret += ts.reward;
      }
      total += ret;
      ++e;
      guard.ok();
    } catch (const EpisodeAborted& ex) {
      guard.aborted(ex, a.spec.name + ": Agent::evaluate");
    }
  }
  return total / episodes;
}

}  // namespace hympo
