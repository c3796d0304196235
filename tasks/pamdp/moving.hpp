// SPDX-License-Identifier: Apache-2.0
// Moving and Sliding (gym-hybrid, Hirtz 2021; run by the hybrid-action literature beside
// Platform and Goal): a point agent on the square [-1, 1]^2 must stop inside a target circle of
// radius 0.1. Three parameterised actions: accelerate(a), turn(r) and break; Sliding differs in
// how accelerating changes the velocity (the velocity keeps its own direction; a push adds to
// it as a vector), so the agent drifts after turning.
//
// Written from gym-hybrid's published code (thomashirtz/gym-hybrid: gym_hybrid/environments.py
// and agents.py, the copy in its forks is the same); no code is taken from it. The rules:
// - constants: max turn pi/2, max acceleration 0.5, time step 0.005, 200 steps, a penalty of
//   0.001 per step, break value 0.1, target radius 0.1;
// - reset: the target's centre at U(-0.9, 0.9)^2, the agent at U(-1, 1)^2 at rest, facing
//   U(0, 2 pi);
// - accelerate(a), a in [0, 1]: Moving adds 0.5 a to the speed (the agent moves along its
//   heading); Sliding adds the vector 0.5 a along the heading to the velocity (speed and
//   direction). turn(r), r in [-1, 1]: the heading turns by r pi/2. break: the speed drops by
//   0.1, to 0 when below 0.1 (Sliding: a stopped velocity takes the heading's direction). Then
//   every action moves the agent by 0.005 x its velocity;
// - the reward: the distance gained minus 0.001, plus 1 on success; success is being inside the
//   target at speed exactly 0 (only a break stops the agent) and ends the episode; leaving the
//   square or passing 200 steps ends it with reward -1 (the step counter is checked after it is
//   raised: the 201st step is the one that ends it, as there);
// - the observation (10): x, y, speed, cos and sin of the heading, the target's x and y, the
//   distance, whether the agent is inside the target (0 / 1), and steps / 200.
// Deliberate differences, none of which changes a transition's distribution:
// - the action is HybridSpace<Continuous<2>, Categorical<3>> with bounds [0, 1] for a and
//   [-1, 1] for r (gym-hybrid's own Box), each clamped; the category picks the action and only
//   its own parameter is used, as there;
// - hympo's Rng instead of numpy's;
// - the episode's ends: success and leaving the square end with discount 0; the step limit
//   too, as there (its reward of -1 makes it a terminal outcome, not a cut).
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/env/env.hpp>
#include <hympo/spaces/spaces.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace moving {

struct Constants {
  static constexpr double pi = 3.14159265358979323846;
  static constexpr double max_turn = pi / 2, max_acceleration = 0.5, dt = 0.005, penalty = 0.001;
  static constexpr double break_value = 0.1, field = 1.0, target_radius = 0.1;
  static constexpr int max_step = 200;
};

enum Act { accelerate = 0, turn = 1, brake = 2 };

/// The agent's kinematics; `sliding` selects gym-hybrid's SlidingAgent, else MovingAgent.
struct Body {
  double x = 0, y = 0, speed = 0, theta = 0, phi = 0;  ///< theta: heading; phi: velocity's direction (Sliding)
  bool sliding = false;
  void accelerate(double value) {
    if (sliding) {  // the sum of the polar vectors (speed, phi) and (value, theta)
      const double d = phi - theta;
      const double s = std::sqrt(value * value + speed * speed + 2 * value * speed * std::cos(d));
      phi = theta + std::atan2(speed * std::sin(d), value + speed * std::cos(d));
      speed = s;
    } else {
      speed += value;
    }
    advance();
  }
  void brake() {
    speed = speed < Constants::break_value ? 0.0 : speed - Constants::break_value;
    if (sliding && speed == 0) phi = theta;
    advance();
  }
  void turn(double value) {
    theta = std::fmod(theta + value, 2 * Constants::pi);
    if (theta < 0) theta += 2 * Constants::pi;  // Python's % is never negative
    advance();
  }
  void advance() {
    const double angle = sliding ? phi : theta;
    x += Constants::dt * speed * std::cos(angle);
    y += Constants::dt * speed * std::sin(angle);
  }
};

/// The hympo environment: Moving (sliding = false) or Sliding.
template <bool Sliding>
class Task {
 public:
  using action_space = hympo::HybridSpace<hympo::Continuous<2>, hympo::Categorical<3>>;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = Sliding ? "sliding" : "moving";
    s.observation_dims = 10;
    s.action_low = hympo::VectorX(2);
    s.action_low << 0.0f, -1.0f;
    s.action_high = hympo::VectorX::Constant(2, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    const double limit = Constants::field - Constants::target_radius;
    tx_ = rng.uniform(-limit, limit);
    ty_ = rng.uniform(-limit, limit);
    body_ = Body{};
    body_.sliding = Sliding;
    body_.x = rng.uniform(-Constants::field, Constants::field);
    body_.y = rng.uniform(-Constants::field, Constants::field);
    body_.theta = rng.uniform(0.0, 2 * Constants::pi);
    body_.phi = Sliding ? 0.0 : body_.theta;  // gym-hybrid's SlidingAgent starts with phi = 0
    steps_ = 0;
    reached_ = false;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const double last = distance();
    ++steps_;
    last_ = a;
    switch (a.discrete[0]) {
      case turn:
        body_.turn(Constants::max_turn * std::clamp(static_cast<double>(a.continuous(1)), -1.0, 1.0));
        break;
      case accelerate:
        body_.accelerate(Constants::max_acceleration * std::clamp(static_cast<double>(a.continuous(0)), 0.0, 1.0));
        break;
      default:
        body_.brake();
    }
    hympo::TimeStep ts{hympo::StepType::mid, last - distance() - Constants::penalty, 1.0, observation()};
    if (distance() < Constants::target_radius && body_.speed == 0) {
      reached_ = true;
      ts.reward += 1.0;
      ts.type = hympo::StepType::last;
      ts.discount = 0.0;
    } else if (std::abs(body_.x) > Constants::field || std::abs(body_.y) > Constants::field ||
               steps_ > Constants::max_step) {
      ts.reward = -1.0;
      ts.type = hympo::StepType::last;
      ts.discount = 0.0;
    }
    return ts;
  }
  double distance() const { return std::hypot(body_.x - tx_, body_.y - ty_); }
  hympo::VectorX observation() const {
    hympo::VectorX o(10);
    o << static_cast<float>(body_.x), static_cast<float>(body_.y), static_cast<float>(body_.speed),
        static_cast<float>(std::cos(body_.theta)), static_cast<float>(std::sin(body_.theta)), static_cast<float>(tx_),
        static_cast<float>(ty_), static_cast<float>(distance()), distance() > Constants::target_radius ? 0.0f : 1.0f,
        static_cast<float>(static_cast<double>(steps_) / Constants::max_step);
    return o;
  }
  bool reached_goal() const { return reached_; }
  Body& body() { return body_; }
  const Body& body() const { return body_; }
  double target_x() const { return tx_; }
  double target_y() const { return ty_; }
  void set_target(double x, double y) { tx_ = x, ty_ = y; }
  /// The action of the last step, as the agent sent it (recordings).
  const hympo::Action<action_space>& last_action() const { return last_; }

 private:
  Body body_{};
  hympo::Action<action_space> last_{};
  double tx_ = 0, ty_ = 0;
  int steps_ = 0;
  bool reached_ = false;
};

using Moving = Task<false>;
using Sliding = Task<true>;

}  // namespace moving
