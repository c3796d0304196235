// SPDX-License-Identifier: Apache-2.0
// A search policy for Robot Soccer Goal under the benchmark's rule (kick-to aims at (x, x)):
// at each decision it simulates every shot on a grid of y, and (to a given depth) every
// kick-to on a grid of x followed by the best continuation, from copies of the simulator with
// fresh noise, and plays the choice with the best estimated scoring rate. It uses the
// simulator's full state, which no agent observes exactly, so what it scores is what the model
// allows, not what a learner should be expected to reach: a yardstick that tells a modelling
// error (the literature's figures impossible here) from a learning problem (possible, not
// found). The estimates are noisy (a few simulations per choice), so the search is a lower
// bound on the best policy's rate, and its own score is measured on fresh episodes.
#pragma once

#include <vector>

#include "goal_sim.hpp"

namespace goal {

struct Search {
  int depth = 1;         ///< kick-tos the search may plan before its shot
  int kick_samples = 3;  ///< simulations of each kick-to
  int shot_samples = 4;  ///< simulations of each shot
  hympo::Rng rng{777};   ///< the search's own noise (independent of the episode's)

  struct Choice {
    double value = -1;  ///< estimated scoring rate
    Act act = shoot_left;
    double x = 0, y = 0;  ///< kick-to's x (the target (x, x)), or the shot's y
  };

  /// The grid of kick-to x: fine near the origin, where the useful kicks are, coarse beyond.
  static std::vector<double> kick_grid() {
    std::vector<double> v;
    for (double x = 0; x <= 6.0; x += 0.5) v.push_back(x);
    for (double x = 7; x <= 20.0; x += 1.0) v.push_back(x);
    return v;
  }

  Choice best(const Sim& s, int d) {
    Choice c;
    for (double y = -7.0; y <= 7.0; y += 0.5) {
      int goals = 0;
      for (int k = 0; k < shot_samples; ++k) {
        Sim t = s;
        t.rng = rng.split();
        goals += perform(t, shoot_left, {}, y).end == Sim::End::goal;
      }
      const double v = goals / static_cast<double>(shot_samples);
      if (v > c.value) c = {v, shoot_left, 0, y};
    }
    if (d == 0) return c;
    for (double x : kicks_) {
      double v = 0;
      for (int k = 0; k < kick_samples; ++k) {
        Sim t = s;
        t.rng = rng.split();
        if (perform(t, kick_to, {x, x}, 0).end == Sim::End::none) v += best(t, d - 1).value;
      }
      v /= kick_samples;
      if (v > c.value) c = {v, kick_to, x, 0};
    }
    return c;
  }

  /// One episode from `sim`'s state (reset by the caller), played by the search; true if it
  /// scored. Each kick-to spends one level of the depth; the 100-action limit cannot be reached.
  bool play(Sim& sim) {
    for (int d = depth;;) {
      const Choice c = best(sim, d);
      if (c.act != kick_to) return perform(sim, c.act, {}, c.y).end == Sim::End::goal;
      if (perform(sim, kick_to, {c.x, c.x}, 0).end != Sim::End::none) return false;
      d = d > 0 ? d - 1 : 0;
    }
  }

 private:
  std::vector<double> kicks_ = kick_grid();
};

}  // namespace goal
