// SPDX-License-Identifier: Apache-2.0
// Robot Soccer Goal (Masson, Ranchod and Konidaris, "Reinforcement Learning with Parameterized
// Actions", AAAI 2016), as the parameterised-action literature runs it: a striker starts on the
// half-way line with the ball at its feet and must score past a keeper. Each agent step is one
// parameterised action, simulated in ticks until it is over:
//   kick-to(x, y)        kick the ball so that it would come to rest at the target, measured
//                        from the player, running to it first when it is out of reach; over
//                        when the ball has (nearly) stopped and is in reach again;
//   shoot-goal-left(y),  kick at the point y of the goal line (the same primitive; the two
//   shoot-goal-right(y)  choices exist so that a policy can prefer one side per state); a shot
//                        is the episode's last action: it runs until the ball is in the net,
//                        caught or out.
// The keeper moves to intercept a ball heading for the goal and otherwise towards where the
// ball will stop; it catches every ball within 2 of it.
//
// Two tasks (KickRule):
//   Goal (task "goal")            the benchmark. Masson et al.'s simulator and the gym port that
//                                 P-DQN, MP-DQN and HyAR run (gym-goal) pass kick-to its first
//                                 parameter only, and kick_to subtracts the player's position
//                                 from that scalar by numpy broadcasting: the target is the point
//                                 (x, x), and kick-to's y does nothing. Kept, since every
//                                 published figure was measured on it; the y parameter stays in
//                                 the action space, as it does there. The observation adds the
//                                 three features that MP-DQN's and HyAR's GoalObservationWrapper
//                                 append (17 dims).
//   GoalKickXY ("goal-kick-xy")   our variant: kick-to aims at (x, y). It allows a one-touch
//                                 strike from every start (the tests), so it is never set
//                                 against published numbers. 14-dim observation, as before the
//                                 reference rule was restored (its committed policy still runs).
//
// Rewards, normalised as MP-DQN (Bester, James and Konidaris 2019) runs the domain (its reward
// scale 1/50): a goal gives 1; a caught ball, a ball out of play or the 100-action limit gives
// minus the ball's distance to the goal mouth over 50; every other step 0. A goal, a catch and
// the ball leaving the pitch end the episode; so does the action limit, which the domain
// scores as a terminal (the distance penalty), so it ends with discount 0 as well.
//
// Written from the paper's description and checked rule by rule against gym-goal's
// goal_env.py, config.py and util.py (cycraig/gym-goal; the copy in HyAR's repository is the
// same) and MP-DQN's common/goal_domain.py; no code is taken from either. The constants are the
// domain's, from the RoboCup soccer server manual 7.07: the half pitch [0, 20] x [-15, 15] with
// the goal mouth on x = 20, 14.02 wide and 2.44 deep, the goal area 5.5 x 18.32; player size
// 0.9, power rate 0.006, velocity decay 0.4, speed and acceleration limits 1 (per component),
// noise 0.1; ball size 0.4, power rate 0.027, decay 0.94, limits 2.7, noise 0.05; kickable
// distance 1.6, catchable 2.0 (catch probability 1), inertia moment 5, power in [-100, 100];
// the kick-to target in [0, 40] x [-15, 15], a shot's y in [-7.01, 7.01]; the keeper runs with
// power 20 to a shot's path, else jogs with 8 to where the ball stops; the player dashes with 10.
// The same as the reference: the tick order (player's action, keeper, motion of player, keeper,
// ball, the three pairwise separations, then net / catch / out), the action's end (a kick-to
// when the ball is kickable and slower than 0.1; a shot at the episode's end), the 100-action
// limit scored without simulating, the reset (player at (0, U(-15, 15)) facing the goal's
// centre, the ball 1.6 - 1e-12 ahead, the keeper at its target), the acceleration noise that
// scales the direction angle (theta (1 + U(-r, r))).
// Deliberate differences, none of which changes a transition's distribution:
//   - the noise comes from hympo's Rng, not numpy's, and no number is drawn for the catch
//     (the reference draws one per tick and compares it with probability 1);
//   - a tick guard (5000 ticks per action) ends an action that would never end; the reference
//     has none; no episode in the tests comes near it;
//   - the observation is scaled to [0, 1] (the 14 state entries as the domain's SCALE/SHIFT
//     vectors, the wrapper's features from their declared bounds), where MP-DQN's
//     ScaledStateWrapper maps the same bounds to [-1, 1]: an affine map of the same numbers;
//   - rewards are given already scaled by 1/50 (MP-DQN scales them in its training loop).
//
// Observation: the player's position, velocity and orientation, the keeper's position,
// velocity and orientation, the ball's position and velocity (14); for "goal" also the unit
// vector from the keeper to the ball and the keeper's projection onto the goal line from the
// ball (clipped to [-7.01, 14.02], the wrapper's own bounds).
//
// The action: HybridSpace<Continuous<4>, Categorical<3>>: (kick-to x, kick-to y, shoot-left y,
// shoot-right y), each given in [-1, 1] and mapped linearly to its range; the category picks the
// action and only its own parameters are used.
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/env/env.hpp>
#include <hympo/spaces/spaces.hpp>

#include "goal_sim.hpp"

namespace goal {

/// Where kick-to aims (see the file's comment).
enum class KickRule {
  reference,  ///< the benchmark's (x, x): kick-to's y parameter does nothing
  xy          ///< our variant: (x, y)
};

/// The hympo environment: "goal" (KickRule::reference) or "goal-kick-xy" (KickRule::xy).
template <KickRule Rule>
class GoalTask {
 public:
  using action_space = hympo::HybridSpace<hympo::Continuous<4>, hympo::Categorical<3>>;
  static constexpr KickRule rule = Rule;
  static constexpr bool reference = Rule == KickRule::reference;
  static constexpr const char* name = reference ? "goal" : "goal-kick-xy";
  static constexpr hympo::Index observation_dims = reference ? 17 : 14;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = name;
    s.observation_dims = observation_dims;
    s.action_low = hympo::VectorX::Constant(4, -1.0f);
    s.action_high = hympo::VectorX::Constant(4, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    sim_.rng = rng.split();
    sim_.reset();
    actions_ = 0;
    scored_ = false;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }
  /// The kick-to target of the continuous action `u` (each entry in [-1, 1]).
  static Vec2 kick_target(const hympo::VectorX& u) {
    const double x = Ranges::map(0, u(0));
    return reference ? Vec2{x, x} : Vec2{x, Ranges::map(1, u(1))};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    last_ = a;
    const int k = a.discrete[0];
    const double y = Ranges::map(k == shoot_left ? 2 : 3, a.continuous(k == shoot_left ? 2 : 3));
    return play(sim_, ++actions_, static_cast<Act>(k), kick_target(a.continuous), y, reference, scored_);
  }
  bool scored() const { return scored_; }
  /// The Platform's protocol name for the same question (hympo_pamdp evaluates both alike).
  bool reached_goal() const { return scored_; }
  Sim& sim() { return sim_; }
  const Sim& sim() const { return sim_; }
  /// The action of the last step (a recording's channels).
  const hympo::Action<action_space>& last_action() const { return last_; }

 private:
  hympo::Action<action_space> last_;
  hympo::VectorX observation() const { return reference ? sim_.observation_with_features() : sim_.observation(); }

  Sim sim_;
  int actions_ = 0;
  bool scored_ = false;
};

using Goal = GoalTask<KickRule::reference>;
using GoalKickXY = GoalTask<KickRule::xy>;

}  // namespace goal
