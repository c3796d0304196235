// SPDX-License-Identifier: Apache-2.0
// Hard Goal (Li et al., HyAR, ICLR 2022): the benchmark's Robot Soccer Goal (goal.hpp, the
// reference kick-to rule and the 17-number observation) with each shot split into five
// parameterised shots, each aiming within its own part of the goal mouth: 11 discrete actions
// and 12 parameters where Goal has 3 and 4.
//
// Written from HyAR's published code (TJU-DRL-LAB/AI-Optimizer, HyAR/Raw_RL/
// main_hard_goal_pdqn.py and its siblings: `pad_action` and `true_action`, applied before
// MP-DQN's ScaledParameterisedActionWrapper); no code is taken from it. The rules:
// - action 0 is kick-to with parameters 0 and 1, as in Goal;
// - actions 1..5 shoot at the left post's side (Goal's shoot-left) and actions 6..10 at the
//   right's (shoot-right); shot j of each (j = 0..4) uses its own parameter, 2 + j resp. 7 + j;
// - shot j's parameter u in [-1, 1] becomes u m_j + o_j in the scaled shot range [-1, 1], with
//   m_j = (c_j0 - c_j1) / 2 and o_j = c_j0 - m_j for HyAR's intervals c = [-1, -0.6],
//   [-0.6, -0.2], [0.2, 0.2], [0.2, 0.6], [0.6, 1]. So u = -1 aims at c_j1 and u = 1 at c_j0.
//   The middle interval is written [0.2, 0.2] there (where [-0.2, 0.2] would fill the gap), so
//   shot 2 always aims at 0.2; kept, because the published figures were measured with it;
// - everything else is Goal's: the simulator, the reward, the episode's end, the observation.
// Deliberate differences: Goal's (goal.hpp), and none besides.
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/env/env.hpp>
#include <hympo/spaces/spaces.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

#include "goal_sim.hpp"

namespace goal {

/// HyAR's five sub-ranges of the scaled shot parameter, as (c0, c1) pairs.
inline constexpr std::array<std::array<double, 2>, 5> hard_goal_intervals = {
    {{-1.0, -0.6}, {-0.6, -0.2}, {0.2, 0.2}, {0.2, 0.6}, {0.6, 1.0}}};

class HardGoal {
 public:
  using action_space = hympo::HybridSpace<hympo::Continuous<12>, hympo::Categorical<11>>;
  static constexpr hympo::Index observation_dims = 17;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "hard-goal";
    s.observation_dims = observation_dims;
    s.action_low = hympo::VectorX::Constant(12, -1.0f);
    s.action_high = hympo::VectorX::Constant(12, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    sim_.rng = rng.split();
    sim_.reset();
    actions_ = 0;
    scored_ = false;
    return {hympo::StepType::first, 0.0, 1.0, sim_.observation_with_features()};
  }
  /// Shot j's parameter u (in [-1, 1]) in the scaled shot range [-1, 1] (HyAR's true_action).
  static double scaled_shot(int j, double u) {
    const auto& c = hard_goal_intervals[static_cast<std::size_t>(j)];
    const double m = (c[0] - c[1]) / 2, o = c[0] - m;
    return std::clamp(u, -1.0, 1.0) * m + o;
  }
  /// Goal's action (kick-to, shoot-left or shoot-right) and the shot's y for action k.
  static std::pair<Act, double> shot(int k, const hympo::VectorX& u) {
    if (k == 0) return {kick_to, 0.0};
    const bool left = k <= 5;
    const int j = left ? k - 1 : k - 6;
    return {left ? shoot_left : shoot_right, Ranges::map(left ? 2 : 3, scaled_shot(j, u(1 + k)))};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    last_ = a;
    const auto [act, y] = shot(a.discrete[0], a.continuous);
    const double x = Ranges::map(0, a.continuous(0));
    // The reference kick-to rule (goal.hpp), Goal's step (goal_sim.hpp's play).
    return play(sim_, ++actions_, act, Vec2{x, x}, y, true, scored_);
  }
  bool scored() const { return scored_; }
  bool reached_goal() const { return scored_; }
  Sim& sim() { return sim_; }
  const Sim& sim() const { return sim_; }
  /// The action of the last step (a recording's channels).
  const hympo::Action<action_space>& last_action() const { return last_; }

 private:
  hympo::Action<action_space> last_;
  Sim sim_;
  int actions_ = 0;
  bool scored_ = false;
};

}  // namespace goal
