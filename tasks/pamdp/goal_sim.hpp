// SPDX-License-Identifier: Apache-2.0
// Robot Soccer Goal's simulator (goal.hpp has the task, its sources and its differences from the
// reference): the constants, the entities' motion and noise, the striker's primitives (turn,
// dash, kick, kick-to, shoot), the keeper, collisions, the episode's ends, the observation, and
// one parameterised action ticked to its end (perform). The rule of where kick-to aims is the
// task's (goal.hpp), so the simulator takes the target as given.
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/core/types.hpp>
#include <hympo/env/env.hpp>

#include "tick_hook.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace goal {

struct Constants {
  static constexpr double half_length = 20.0;  ///< the goal line (the pitch's length 40, halved)
  static constexpr double half_width = 15.0;   ///< the touch lines at y = +-15 (width 30)
  static constexpr double goal_width = 14.02, goal_depth = 2.44;
  static constexpr double goal_area_length = 5.5, goal_area_width = 18.32;
  static constexpr double kickable = 0.9 + 0.7, catchable = 2.0, inertia_moment = 5.0;
  static constexpr double min_power = -100.0, max_power = 100.0;
  static constexpr int action_limit = 100;
  /// A guard on the ticks of one action (a shot ends the episode within a few hundred).
  static constexpr int tick_limit = 5000;
};

/// An entity's physical constants.
struct Body {
  double power_rate, size, rand, accel_max, speed_max, decay;
};
inline constexpr Body player_body{0.006, 0.9, 0.1, 1.0, 1.0, 0.4};
inline constexpr Body ball_body{0.027, 0.4, 0.05, 2.7, 2.7, 0.94};

struct Vec2 {
  double x = 0, y = 0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double norm() const { return std::sqrt(x * x + y * y); }
};
inline Vec2 unit(double theta) { return {std::cos(theta), std::sin(theta)}; }
/// The angle of the line from a to b.
inline double angle_between(Vec2 a, Vec2 b) { return std::atan2(b.y - a.y, b.x - a.x); }
/// The angle in [-pi, pi].
inline double wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}
inline bool angle_close(double a, double b) { return std::abs(wrap(a - b)) < std::numbers::pi / 8; }

struct Entity {
  Body body;
  Vec2 pos{}, vel{};
  double orientation = 0;  ///< players only

  void update() {
    pos = pos + vel;
    vel = vel * body.decay;
  }
  double distance(const Entity& o) const { return (pos - o.pos).norm(); }
  /// A push of `power` in direction theta, with the body's noise (rng null: none), then the
  /// acceleration and speed limits per component.
  void accelerate(double power, double theta, hympo::Rng* rng) {
    Vec2 noise{};
    if (rng) {
      theta *= 1.0 + rng->uniform(-body.rand, body.rand);
      const double r = body.rand * vel.norm();
      noise = {rng->uniform(-r, r), rng->uniform(-r, r)};
    }
    Vec2 a = unit(theta) * (power * body.power_rate) + noise;
    a = {std::clamp(a.x, -body.accel_max, body.accel_max), std::clamp(a.y, -body.accel_max, body.accel_max)};
    vel = vel + a;
    vel = {std::clamp(vel.x, -body.speed_max, body.speed_max), std::clamp(vel.y, -body.speed_max, body.speed_max)};
  }
};

/// The striker's and keeper's moves (kept apart from the episode so the tests can drive them).
struct Sim {
  Entity player{player_body}, keeper{player_body}, ball{ball_body};
  bool noise = true;  ///< the entities' noise (off: deterministic, for tests)
  hympo::Rng rng;
  pamdp_support::TickHook on_tick;  ///< called after each tick of perform() (a recording's frames)

  hympo::Rng* r() { return noise ? &rng : nullptr; }

  /// The kick power factor: less when the ball is off the player's heading or far.
  double kick_power() const {
    const double dir = std::abs(wrap(angle_between(player.pos, ball.pos) - player.orientation));
    return 1.0 - 0.25 * dir / std::numbers::pi - 0.25 * player.distance(ball) / Constants::kickable;
  }
  bool can_kick() const { return player.distance(ball) <= Constants::kickable; }
  void turn(double angle) { player.orientation += wrap(angle) / (1.0 + Constants::inertia_moment * player.vel.norm()); }
  void dash(double power) {
    player.accelerate(std::clamp(power, Constants::min_power, Constants::max_power), player.orientation, r());
  }
  /// Kicks the ball with `power` towards the absolute direction theta (if it is in reach).
  void kick_towards(double power, double theta) {
    if (!can_kick()) return;
    power = std::clamp(power, Constants::min_power, Constants::max_power) * kick_power();
    ball.accelerate(power, player.orientation + (theta - player.orientation), r());
  }
  /// Turns to face the ball, else runs at it.
  void to_ball() {
    const double theta = angle_between(player.pos, ball.pos);
    if (!angle_close(player.orientation, theta))
      turn(theta - player.orientation);
    else if (!can_kick())
      dash(10.0);
  }
  /// One tick of kick-to(target): run to the ball, or kick it with the power that would bring
  /// it to rest at target (measured from the player), less its current velocity.
  void kick_to(Vec2 target) {
    if (!can_kick()) return to_ball();
    const Vec2 a = (target - player.pos) * (1.0 - ball.body.decay) - ball.vel;
    kick_towards(a.norm() / (kick_power() * ball.body.power_rate), std::atan2(a.y, a.x));
  }
  void shoot(double y) {
    y = std::clamp(y, -Constants::goal_width / 2, Constants::goal_width / 2);
    kick_to({Constants::half_length + ball.body.size, y});
  }

  /// Where the keeper stands for a ball at rest: on the line from the ball to the goal's
  /// centre, at the ball's x but no nearer the centre line than the goal area's front.
  static Vec2 keeper_target(Vec2 b) {
    const double grad = -b.y / (Constants::half_length - b.x), yint = b.y - grad * b.x;
    double x = b.x;
    if (b.x >= Constants::half_length - Constants::goal_area_length)
      x = ((b.y < -Constants::goal_area_width / 2 ? -1.0 : 1.0) * Constants::goal_area_width / 2 - yint) / grad;
    x = std::clamp(x, Constants::half_length - Constants::goal_area_length, Constants::half_length);
    const double y = std::clamp(grad * x + yint, -Constants::goal_area_width / 2, Constants::goal_area_width / 2);
    return {x, y};
  }
  /// The keeper: when the ball will end beyond the goal line within reach of the mouth, run
  /// hard (power 20) to the nearest point of its path; otherwise jog (8) to where it stops.
  void keeper_move() {
    const Vec2 end = ball.pos + ball.vel * (1.0 / (1.0 - ball.body.decay));
    const Vec2 d = end - ball.pos;
    const double grad = d.x != 0.0 ? d.y / d.x : 0.0;
    const double yint = ball.pos.y - grad * ball.pos.x;
    const double goal_y = grad * Constants::half_length + yint;
    const double reach = Constants::goal_width / 2 + Constants::catchable;
    if (end.x > Constants::half_length && -reach <= goal_y && goal_y <= reach && grad != 0.0) {
      const double grad2 = -1.0 / grad, yint2 = keeper.pos.y - grad2 * keeper.pos.x;
      const double bx = (yint2 - yint) / (grad - grad2);
      const Vec2 target{bx, grad * bx + yint};
      keeper.accelerate(20.0, angle_between(keeper.pos, target), r());
      keeper.orientation = angle_between(keeper.pos, target);
    } else {
      keeper.orientation = angle_between(keeper.pos, end);
      keeper.accelerate(8.0, angle_between(keeper.pos, end), r());
    }
  }

  static bool in_area(Vec2 p, double left, double right, double bottom, double top) {
    return left <= p.x && p.x <= right && bottom <= p.y && p.y <= top;
  }
  bool in_net() const {
    return in_area(ball.pos, Constants::half_length, Constants::half_length + Constants::goal_depth,
                   -Constants::goal_width / 2, Constants::goal_width / 2);
  }
  bool in_field() const {
    return in_area(ball.pos, 0.0, Constants::half_length, -Constants::half_width, Constants::half_width);
  }
  /// The ball's distance to the goal mouth (the segment x = 20, |y| <= 7.01).
  double goal_distance() const {
    const Vec2 b = ball.pos;
    const double h = Constants::goal_width / 2;
    if (b.x < Constants::half_length) {
      if (b.y < -h) return (b - Vec2{Constants::half_length, -h}).norm();
      if (b.y > h) return (b - Vec2{Constants::half_length, h}).norm();
      return Constants::half_length - b.x;
    }
    if (b.y < -h) return h - b.y;  // as the domain measures it beyond the goal line
    if (b.y > h) return b.y - h;
    return 0.0;
  }

  /// Pushes overlapping entities apart, half the overlap each, and reverses both velocities.
  static void separate(Entity& a, Entity& b) {
    const double d = a.distance(b);
    if (!(d < a.body.size + b.body.size)) return;
    const double overlap = (a.body.size + b.body.size - d) / 2;
    const double ab = angle_between(a.pos, b.pos), ba = angle_between(b.pos, a.pos);
    a.pos = a.pos + unit(ba) * overlap;
    b.pos = b.pos + unit(ab) * overlap;
    a.vel = a.vel * -1.0;
    b.vel = b.vel * -1.0;
  }

  enum class End { none, goal, caught, out };
  /// One tick: the player's action, the keeper's move, every entity's motion, collisions, and
  /// the episode's end.
  template <class PlayerAction>
  End tick(PlayerAction&& act) {
    act();
    keeper_move();
    player.update();
    keeper.update();
    ball.update();
    separate(player, keeper);
    separate(player, ball);
    separate(keeper, ball);
    if (in_net()) return End::goal;
    if (keeper.distance(ball) < Constants::catchable) return End::caught;
    if (!in_field()) return End::out;
    return End::none;
  }

  void reset() { reset_at(rng.uniform(-Constants::half_width, Constants::half_width)); }
  /// The start state with the player at (0, y).
  void reset_at(double y) {
    player.pos = {0.0, y};
    player.vel = {};
    player.orientation = angle_between(player.pos, {Constants::half_length, 0.0});
    // Just inside the kickable distance, so that the first action can kick.
    ball.pos = player.pos + unit(player.orientation) * (Constants::kickable - 1e-12);
    ball.vel = {};
    keeper.pos = keeper_target(ball.pos);
    keeper.vel = {};
    keeper.orientation = angle_between(keeper.pos, ball.pos);
  }

  hympo::VectorX observation() const {
    const double pi = std::numbers::pi, L = Constants::half_length, W = 2 * Constants::half_width;
    const double w2 = Constants::half_width;
    const std::array<double, 14> s = {(player.pos.x) / L,
                                      (player.pos.y + w2) / W,
                                      (player.vel.x + 1.0) / 2.0,
                                      (player.vel.y + 1.0) / 2.0,
                                      (wrap(player.orientation) + pi) / (2 * pi),
                                      (keeper.pos.x) / L,
                                      (keeper.pos.y + w2) / W,
                                      (keeper.vel.x + 1.0) / 2.0,
                                      (keeper.vel.y + 1.0) / 2.0,
                                      (wrap(keeper.orientation) + pi) / (2 * pi),
                                      (ball.pos.x) / L,
                                      (ball.pos.y + w2) / W,
                                      (ball.vel.x + 3.0) / 6.0,
                                      (ball.vel.y + 3.0) / 6.0};
    hympo::VectorX o(14);
    for (std::size_t i = 0; i < s.size(); ++i) o(static_cast<hympo::Index>(i)) = static_cast<float>(s[i]);
    return o;
  }

  /// The keeper's projection onto the goal line along the line from the ball through the
  /// keeper, clipped to [-7.01, 14.02] (MP-DQN's keeper_projection, its bounds included).
  double keeper_projection() const {
    const double h = Constants::goal_width / 2;
    if (keeper.pos.x == ball.pos.x) return keeper.pos.y < ball.pos.y ? -h : h;
    const double grad = (keeper.pos.y - ball.pos.y) / (keeper.pos.x - ball.pos.x);
    return std::clamp(grad * Constants::half_length + ball.pos.y - grad * ball.pos.x, -h, Constants::goal_width);
  }
  /// observation() and the three features of MP-DQN's GoalObservationWrapper: the unit vector
  /// from the keeper to the ball, each (u + 1) / 2, and (keeper_projection() + 7.01) / 21.03.
  hympo::VectorX observation_with_features() const {
    hympo::VectorX o(17);
    o.head(14) = observation();
    const Vec2 d = ball.pos - keeper.pos;
    const double n = d.norm();
    const Vec2 u = n > 0.0 ? d * (1.0 / n) : Vec2{};
    const double h = Constants::goal_width / 2;
    o(14) = static_cast<float>((u.x + 1.0) / 2.0);
    o(15) = static_cast<float>((u.y + 1.0) / 2.0);
    o(16) = static_cast<float>((keeper_projection() + h) / (h + Constants::goal_width));
    return o;
  }
};

enum Act { kick_to = 0, shoot_left = 1, shoot_right = 2 };

/// The parameters' ranges, in the order of the continuous action.
struct Ranges {
  static constexpr double lo[4] = {0.0, -Constants::half_width, -Constants::goal_width / 2, -Constants::goal_width / 2};
  static constexpr double hi[4] = {2 * Constants::half_length, Constants::half_width, Constants::goal_width / 2,
                                   Constants::goal_width / 2};
  static double map(int i, double u) { return lo[i] + (std::clamp(u, -1.0, 1.0) + 1.0) / 2.0 * (hi[i] - lo[i]); }
};

/// One parameterised action ticked to its end (see the file's comment).
struct Outcome {
  Sim::End end = Sim::End::none;
  int ticks = 0;
};
inline Outcome perform(Sim& s, Act a, Vec2 target, double shot_y) {
  Outcome o;
  for (;;) {
    ++o.ticks;
    o.end = s.tick([&] {
      if (a == kick_to)
        s.kick_to(target);
      else
        s.shoot(shot_y);
    });
    s.on_tick();
    if (o.end != Sim::End::none || o.ticks >= Constants::tick_limit) return o;
    if (a == kick_to && s.can_kick() && s.ball.vel.norm() <= 0.1) return o;
  }
}

/// One agent step of the domain (Goal's and Hard Goal's): the action limit scored without
/// simulating, else the action ticked to its end; a goal scores 1, every other end minus the
/// ball's distance to the goal mouth over 50, with discount 0. `actions` counts this one;
/// `features`: the 17-number observation, else the 14; `scored` is set at an end.
inline hympo::TimeStep play(Sim& sim, int actions, Act act, Vec2 target, double shot_y, bool features, bool& scored) {
  auto obs = [&] { return features ? sim.observation_with_features() : sim.observation(); };
  hympo::TimeStep ts{hympo::StepType::mid, 0.0, 1.0, obs()};
  if (actions >= Constants::action_limit) {  // the domain's limit: scored, not simulated
    ts.type = hympo::StepType::last;
    ts.discount = 0.0;
    ts.reward = -sim.goal_distance() / 50.0;
    return ts;
  }
  const Outcome o = perform(sim, act, target, shot_y);
  ts.observation = obs();
  if (o.end == Sim::End::none && o.ticks < Constants::tick_limit) return ts;
  ts.type = hympo::StepType::last;
  ts.discount = 0.0;
  scored = o.end == Sim::End::goal;
  ts.reward = scored ? 1.0 : -sim.goal_distance() / 50.0;
  return ts;
}

}  // namespace goal
