/// @file retrace.hpp
/// Retrace targets (Munos et al. 2016) in the form of the Hybrid MPO appendix, by the backward
/// recursion over B sequences of T transitions in time-major layout (column t*B + b):
///   G_{T-1} = r_{T-1} + gamma d_{T-1} V(s_T)
///   G_t     = r_t + gamma d_t ( V(s_{t+1}) + c_{t+1} (G_{t+1} - Q'(s_{t+1}, a_{t+1})) )
/// with c_t = lambda min(1, exp(log pi(a_t|s_t) - log b(a_t|s_t))). With a mask (1 real, 0
/// padding past an episode's end, SequenceBatch::mask), the trace is cut at the first padded
/// step, c = 0 there, and padded targets are 0: nothing of the padding reaches a real target.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/types.hpp"

namespace hympo::mpo {

/// q_target: Q'(s_t, a_t) (B*T); v_next: V(s_{t+1}) (B*T); rewards, discounts, log_pi (target
/// policy at the replayed action), log_b (behaviour), mask all B*T. Writes the targets into `out`.
template <class S, class A, class M, class Out>
void retrace_targets(Index batch, Index length, const A& q_target, const A& v_next, const A& rewards,
                     const A& discounts, const A& log_pi, const A& log_b, const M& mask, S gamma, S lambda, Out& out) {
  const Index n = batch * length;
  hympo::detail::check_dim("retrace_targets", "q_target (size)", q_target.size(), n);
  hympo::detail::check_dim("retrace_targets", "v_next (size)", v_next.size(), n);
  hympo::detail::check_dim("retrace_targets", "mask (size)", mask.size(), n);
  out.resize(n);
  for (Index b = 0; b < batch; ++b) {
    Index c = (length - 1) * batch + b;
    S g = mask(c) != S(0) ? rewards(c) + gamma * discounts(c) * v_next(c) : S(0);
    out(c) = g;
    for (Index t = length - 2; t >= 0; --t) {
      const Index c1 = c;  // column of t + 1
      c = t * batch + b;
      if (mask(c) == S(0)) {
        g = S(0);
      } else if (mask(c1) == S(0)) {  // the last real step: bootstrap only
        g = rewards(c) + gamma * discounts(c) * v_next(c);
      } else {
        const S trace = lambda * std::min(S(1), std::exp(std::min(S(log_pi(c1) - log_b(c1)), S(0))));
        g = rewards(c) + gamma * discounts(c) * (v_next(c) + trace * (g - q_target(c1)));
      }
      out(c) = g;
    }
  }
}

/// Every step real (no mask).
template <class S, class A, class Out>
void retrace_targets(Index batch, Index length, const A& q_target, const A& v_next, const A& rewards,
                     const A& discounts, const A& log_pi, const A& log_b, S gamma, S lambda, Out& out) {
  const RowVectorXT<S> all = RowVectorXT<S>::Ones(batch * length);
  retrace_targets(batch, length, q_target, v_next, rewards, discounts, log_pi, log_b, all, gamma, lambda, out);
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp): the learner's instantiation.
HYMPO_INSTANTIATION template void retrace_targets<float, RowVectorXT<float>, RowVectorXT<float>, RowVectorXT<float>>(
    Index, Index, const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&,
    const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&, float,
    float, RowVectorXT<float>&);
#endif

}  // namespace hympo::mpo

namespace hympo {
using mpo::retrace_targets;
}  // namespace hympo
