/// @file config.hpp
/// `MpoConfig`: every knob of one Hybrid MPO learner step, defaulting to the paper's table
/// (Neunert et al. 2019, appendix "Hyperparameters"); `validate()` names the bad field.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <string>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/nn/adam.hpp"

namespace hympo::mpo {

struct MpoConfig {
  double epsilon = 0.1;        ///< E-step bound on KL(q || pi_old) (paper: 0.1)
  double epsilon_mean = 1e-3;  ///< bound on the Gaussian mean KL (paper's epsilon_c = 0.001)
  double epsilon_std = 1e-5;   ///< bound on the Gaussian std KL (decoupled M-step; ours: 100x tighter than the mean)
  double epsilon_discrete = 1e-4;    ///< bound on the mean categorical KL (paper: 0.0001, 0.01 on hardware)
  bool per_dim_constraints = false;  ///< one multiplier per continuous dimension (each with the same epsilon)
  int action_samples = 20;           ///< N actions sampled per state (paper: 20)
  double discount = 0.99;            ///< gamma (paper: 0.99)
  double retrace_lambda = 1.0;       ///< c_t = lambda * min(1, pi/b) (paper: lambda = 1)
  int target_update_period = 250;    ///< learner steps between hard target copies (paper: 250)
  double init_temperature = 1.0;     ///< eta at the start
  double init_alpha_mean = 1.0;      ///< Lagrange multipliers at the start
  double init_alpha_std = 10.0;
  double init_alpha_discrete = 1.0;
  double dual_raw_min = -18.0;  ///< raw dual values are clamped here after each step (softplus(-18) ~ 1.5e-8)
  double grad_clip = 0.0;       ///< global gradient-norm clip for policy and critic (0: off, as in the paper)
  /// Out-of-bounds action penalty (acme MPO's action_penalization, beyond the paper): a second
  /// E-step on the cost -||a - clip(a)|| of every continuous sample, with its own temperature
  /// and KL bound; its weights add to the task's. The critic sees clipped actions, so without
  /// it nothing keeps the Gaussian means inside the bounds.
  bool action_penalty = true;
  double epsilon_penalty = 1e-3;  ///< its E-step bound (acme's default)
  /// Exact E-step over the discrete part (beyond the paper; acme does it for categorical-only
  /// MPO): when the joint discrete choices K_1 x ... x K_d number at most this, every choice
  /// is weighted exactly, paired with each of the N continuous samples (N x J critic values
  /// per state instead of N). 0: off, the discrete part is sampled as in the paper.
  int exact_discrete_limit = 0;
  nn::AdamConfig policy_optimizer{};    ///< Adam 3e-4 (paper)
  nn::AdamConfig critic_optimizer{};    ///< Adam 3e-4 (paper)
  nn::AdamConfig dual_optimizer{1e-2};  ///< duals: Adam 1e-2 (acme, tonic)

  /// Throws ConfigError("MpoConfig.<field> = <value> is invalid; allowed: <range>").
  void validate(const std::string& prefix = "MpoConfig") const;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void MpoConfig::validate(const std::string& prefix) const {
  auto fail = [&](const char* f, double v, const char* range) { hympo::detail::throw_invalid(prefix, f, v, range); };
  auto positive = [&](const char* f, double v) {
    if (!(v > 0 && std::isfinite(v))) fail(f, v, "(0, inf)");
  };
  positive("epsilon", epsilon);
  positive("epsilon_mean", epsilon_mean);
  positive("epsilon_std", epsilon_std);
  positive("epsilon_discrete", epsilon_discrete);
  if (action_samples < 1) fail("action_samples", action_samples, ">= 1");
  if (!(discount >= 0 && discount <= 1)) fail("discount", discount, "[0, 1]");
  if (!(retrace_lambda >= 0 && retrace_lambda <= 1)) fail("retrace_lambda", retrace_lambda, "[0, 1]");
  if (target_update_period < 1) fail("target_update_period", target_update_period, ">= 1");
  positive("init_temperature", init_temperature);
  positive("init_alpha_mean", init_alpha_mean);
  positive("init_alpha_std", init_alpha_std);
  positive("init_alpha_discrete", init_alpha_discrete);
  if (!(dual_raw_min < 0 && std::isfinite(dual_raw_min))) fail("dual_raw_min", dual_raw_min, "(-inf, 0)");
  if (!(grad_clip >= 0 && std::isfinite(grad_clip))) fail("grad_clip", grad_clip, "[0, inf) (0: off)");
  positive("epsilon_penalty", epsilon_penalty);
  if (exact_discrete_limit < 0 || exact_discrete_limit > 4096)
    fail("exact_discrete_limit", exact_discrete_limit, "[0, 4096] (0: off)");
  policy_optimizer.validate(prefix + ".policy_optimizer");
  critic_optimizer.validate(prefix + ".critic_optimizer");
  dual_optimizer.validate(prefix + ".dual_optimizer");
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo::mpo

namespace hympo {
using mpo::MpoConfig;
}  // namespace hympo
