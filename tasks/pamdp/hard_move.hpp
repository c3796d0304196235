// SPDX-License-Identifier: Apache-2.0
// Hard Move(n) (Li et al., "HyAR: Addressing Discrete-Continuous Action Reinforcement Learning
// via Hybrid Action Representation", ICLR 2022): a point agent reaches a target area with n
// evenly spaced actuators, each on or off; the chosen combination pushes with one magnitude.
// The literature's discrete action is the combination, one of 2^n (256 at n = 8, 1024 at
// n = 10), each with its own parameter: what defeats methods that enumerate the discrete
// actions (HyAR reports P-DQN at 0.04 success for n = 8).
//
// Written from HyAR's published code (TJU-DRL-LAB/AI-Optimizer, HyAR/multiagent: core.py,
// environment.py's action type 8, scenarios/simple_move_4_direction_v1.py; the training and
// evaluation loops of HyAR_RL/main_embedding_hard_move_td3.py). No code is taken from it. The
// rules, each checked against those files:
// - the world: a 2-D point of mass 1, time step 0.1, velocity damping 0.25 per step, no speed
//   limit and no collisions. A step: v <- 0.75 v + 0.1 u, then p <- p + 0.1 v.
// - reset: the agent at U(-1, 1)^2 at rest, the target at U(-1, 1)^2.
// - the actuators: actuator i pushes along (cos 2 pi i / n, sin 2 pi i / n), each rounded to
//   three decimals as there. A combination's push is the sum of its actuators' directions,
//   divided by the largest such sum's norm over all 2^n combinations (so the strongest
//   combination has norm 1), times the parameter, times 2: |u| <= 2.
// - the reward after each step: -d^2, d the distance to the target; plus 20 when d <= 0.2,
//   the target's radius. Reaching it is success (the loop's "reward > 4") and ends the episode;
//   otherwise the episode is cut after 30 steps.
// - the observation (4): the agent's velocity and the target's position relative to the agent.
//
// Deliberate differences, none of which changes a transition's distribution:
// - the action is factorised: HybridSpace<Continuous<1>, Categorical<2> x n>, one on/off choice
//   per actuator and one magnitude in [-1, 1] (clamped). Every (combination, parameter) pair
//   of the original is one action here and back: the 2^n - 1 parameters that the original
//   ignores on each step are simply not asked for. Choice i is actuator i; the original orders
//   its combinations by binary code, most significant bit first, a relabelling.
// - hympo's Rng instead of numpy's global stream;
// - success ends the episode with discount 0 (a terminal) and the 30-step cut keeps discount 1
//   (a time limit): the original's replay marks both as done.
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/env/env.hpp>
#include <hympo/spaces/spaces.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

namespace hard_move {

struct Constants {
  static constexpr double dt = 0.1, damping = 0.25, mass = 1.0;
  static constexpr double force_scale = 2.0;     // environment.py: "* 2.0"
  static constexpr double target_radius = 0.2;   // core.py: Agent.target_distance
  static constexpr double success_bonus = 20.0;  // simple_move_4_direction_v1.py: dist2 - 20
  static constexpr int step_limit = 30;          // main_embedding_hard_move_td3.py: max_steps
};

namespace detail {
template <std::size_t>
using OnOff = hympo::Categorical<2>;
template <class Seq>
struct SpaceOf;
template <std::size_t... I>
struct SpaceOf<std::index_sequence<I...>> {
  using type = hympo::HybridSpace<hympo::Continuous<1>, OnOff<I>...>;
};
inline double round3(double x) { return std::round(x * 1000.0) / 1000.0; }
}  // namespace detail

/// The actuators' directions and the normalising norm of Hard Move(N).
template <int N>
struct Actuators {
  static_assert(N >= 2 && N <= 16, "hard_move::Actuators<N>: N in [2, 16]");
  std::array<double, N> x{}, y{};
  double max_norm = 0;  ///< the largest norm of a combination's summed directions
  Actuators() {
    constexpr double pi = 3.14159265358979323846;
    for (int i = 0; i < N; ++i) {
      x[static_cast<std::size_t>(i)] = detail::round3(std::cos(2 * pi * i / N));
      y[static_cast<std::size_t>(i)] = detail::round3(std::sin(2 * pi * i / N));
    }
    for (unsigned mask = 0; mask < (1u << N); ++mask) {
      double sx = 0, sy = 0;
      for (int i = 0; i < N; ++i)
        if (mask >> i & 1u) {
          sx += x[static_cast<std::size_t>(i)];
          sy += y[static_cast<std::size_t>(i)];
        }
      max_norm = std::max(max_norm, std::hypot(sx, sy));
    }
  }
  /// The push of the combination `on` (on[i]: actuator i on) at magnitude `p` in [-1, 1].
  template <class On>
  std::pair<double, double> push(const On& on, double p) const {
    double sx = 0, sy = 0;
    for (int i = 0; i < N; ++i)
      if (on[static_cast<std::size_t>(i)]) {
        sx += x[static_cast<std::size_t>(i)];
        sy += y[static_cast<std::size_t>(i)];
      }
    const double k = Constants::force_scale * p / max_norm;
    return {k * sx, k * sy};
  }
};

/// The hympo environment Hard Move(N).
template <int N>
class HardMove {
 public:
  using action_space = typename detail::SpaceOf<std::make_index_sequence<static_cast<std::size_t>(N)>>::type;
  static constexpr int actuators = N;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "hard-move-" + std::to_string(N);
    s.observation_dims = 4;
    s.action_low = hympo::VectorX::Constant(1, -1.0f);
    s.action_high = hympo::VectorX::Constant(1, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    px_ = rng.uniform(-1.0, 1.0);
    py_ = rng.uniform(-1.0, 1.0);
    tx_ = rng.uniform(-1.0, 1.0);
    ty_ = rng.uniform(-1.0, 1.0);
    vx_ = vy_ = 0;
    steps_ = 0;
    reached_ = false;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    std::array<bool, static_cast<std::size_t>(N)> on{};
    for (int i = 0; i < N; ++i) on[static_cast<std::size_t>(i)] = a.discrete[static_cast<std::size_t>(i)] == 1;
    const double p = std::clamp(static_cast<double>(a.continuous(0)), -1.0, 1.0);
    const auto [ux, uy] = act_.push(on, p);
    advance(ux, uy);
    last_ = a;
    ++steps_;
    const double d = distance();
    reached_ = d <= Constants::target_radius;
    hympo::TimeStep ts{hympo::StepType::mid, -d * d + (reached_ ? Constants::success_bonus : 0.0), 1.0, observation()};
    if (reached_) {
      ts.type = hympo::StepType::last;
      ts.discount = 0.0;
    } else if (steps_ >= Constants::step_limit) {
      ts.type = hympo::StepType::last;  // time limit: discount stays 1
    }
    return ts;
  }
  /// The world's step under a push (ux, uy).
  void advance(double ux, double uy) {
    vx_ = vx_ * (1 - Constants::damping) + ux / Constants::mass * Constants::dt;
    vy_ = vy_ * (1 - Constants::damping) + uy / Constants::mass * Constants::dt;
    px_ += vx_ * Constants::dt;
    py_ += vy_ * Constants::dt;
  }
  hympo::VectorX observation() const {
    hympo::VectorX o(4);
    o << static_cast<float>(vx_), static_cast<float>(vy_), static_cast<float>(tx_ - px_), static_cast<float>(ty_ - py_);
    return o;
  }
  double distance() const { return std::hypot(px_ - tx_, py_ - ty_); }
  bool reached_goal() const { return reached_; }
  const Actuators<N>& actuator_set() const { return act_; }
  /// The agent's and the target's positions, the last action as sent (recordings).
  std::array<double, 4> positions() const { return {px_, py_, tx_, ty_}; }
  const hympo::Action<action_space>& last_action() const { return last_; }
  /// The state, for tests and scripted policies: agent position and velocity, target.
  void set_state(double px, double py, double vx, double vy, double tx, double ty) {
    px_ = px, py_ = py, vx_ = vx, vy_ = vy, tx_ = tx, ty_ = ty;
  }

 private:
  Actuators<N> act_{};
  hympo::Action<action_space> last_{};
  double px_ = 0, py_ = 0, vx_ = 0, vy_ = 0, tx_ = 0, ty_ = 0;
  int steps_ = 0;
  bool reached_ = false;
};

}  // namespace hard_move
