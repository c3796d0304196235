// SPDX-License-Identifier: Apache-2.0
// Platform (Masson, Ranchod and Konidaris, "Reinforcement Learning with Parameterized Actions",
// AAAI 2016): a runner crosses three platforms separated by two gaps to reach the right end,
// avoiding an enemy that patrols each of the first two platforms. Each agent step is one
// parameterised action, simulated in ticks of DT until it is over:
//   run(dx)  accelerate along the ground for 1 s of simulated time (20 ticks);
//   hop(dx)  a high jump (vertical push 35), a horizontal push aimed at covering dx;
//   leap(dx) a long, flat jump (vertical push 25), likewise;
// a jump lasts until the runner stands on a platform again. The reward of a step is the
// distance it moved the runner divided by the course's length, so an episode that reaches the
// end returns 1. The episode ends (discount 0) at the end of the course, in a gap (the runner
// falls below the platforms' top) or on touching an enemy; a 200-action limit cuts it
// otherwise (discount 1).
//
// Written from the paper's description; the geometry and dynamics constants are those of the
// domain as the parameterised-action literature runs it (Masson et al.'s platformer and its
// gym port used by P-DQN and MP-DQN (Bester et al. 2019)): platforms 250, 275 and 50 wide with
// gaps of 225 and 235, 40 high; runner and enemies 20 x 30; enemy speed 30 with noise 0.5;
// DT 0.05; speed limits 100 (70 on the ground) horizontally and 200 vertically; gravity 9.8;
// velocity decay 0.99 per tick; jump noise 1.0; the parameter ranges run [0, 30], hop [0, 720],
// leap [0, 430]. No code is taken from either.
//
// Units are the domain's (pixels, "seconds" of 20 ticks). Velocities change by an impulse per
// tick; positions by velocity x DT. The gravity impulse is applied per tick unscaled by DT
// (-9.8 x 0.05 per tick on the vertical speed), as in the domain.
//
// The action: HybridSpace<Continuous<3>, Categorical<3>>: the category picks run / hop / leap,
// and only its own parameter is used; each parameter is given in [-1, 1] and mapped linearly
// to its range (as the literature's agents see them).
//
// Observation (9): runner x and x-speed, the enemy x and x-speed (the enemy of the platform the
// runner is over), then the current platform's width, the next one's, the gap between them, the
// current platform's start and the height difference (0: the platforms are level), each shifted
// and scaled as the domain does (x by the course length, speeds by their limits, widths by the
// widest platform, the gap by the widest gap).
#pragma once

#include <hympo/core/rng.hpp>
#include <hympo/env/env.hpp>
#include <hympo/spaces/spaces.hpp>

#include "tick_hook.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace platform {

struct Constants {
  static constexpr double platform_height = 40.0;
  static constexpr double width[3] = {250.0, 275.0, 50.0};
  static constexpr double gap[2] = {225.0, 235.0};
  static constexpr double size_x = 20.0, size_y = 30.0;  // the runner's and the enemies' box
  static constexpr double enemy_speed = 30.0, enemy_noise = 0.5, runner_noise = 0.5;
  static constexpr double dt = 0.05;
  static constexpr double max_dx = 100.0, max_dy = 200.0, max_dx_ground = 70.0;
  static constexpr double max_ddx = (max_dx - max_dx_ground) / dt, max_ddy = max_dy / dt;
  static constexpr double jump_noise = 1.0, decay = 0.99, gravity = 9.8;
  static constexpr double hop_push = 35.0, leap_push = 25.0;
  static constexpr double param_max[3] = {30.0, 720.0, 430.0};  // run, hop, leap
  static constexpr double total_width = 250.0 + 275.0 + 50.0 + 225.0 + 235.0;
  static constexpr int action_limit = 200;
  /// Left edge of platform k.
  static constexpr double left(int k) {
    return k == 0 ? 0.0 : k == 1 ? width[0] + gap[0] : width[0] + gap[0] + width[1] + gap[1];
  }
  static constexpr double right(int k) { return left(k) + width[k]; }
};

/// A box: bottom-left corner and size.
struct Box {
  double x = 0, y = 0, w = 0, h = 0;
  /// Strict overlap of the runner's box placed at (px, py) with this one.
  bool overlaps(double px, double py, double pw, double ph) const {
    return x - pw < px && px < x + w && y - ph < py && py < y + h;
  }
};

struct Enemy {
  int platform = 0;
  double x = 0, dx = 0;
  void reset() {
    x = Constants::right(platform) - Constants::size_x;
    dx = -Constants::enemy_speed;
  }
  /// One tick: turn round at (or past) either end of the platform, a noisy speed, a step.
  void tick(hympo::Rng& rng, bool noise) {
    const double lo = Constants::left(platform), hi = Constants::right(platform) - Constants::size_x;
    if (!(lo < x && x < hi)) dx = -dx;
    if (noise) dx += rng.normal() * Constants::enemy_noise * Constants::dt;
    dx = std::clamp(dx, -Constants::enemy_speed, Constants::enemy_speed);
    x = std::clamp(x + dx * Constants::dt, lo, hi);
  }
};

enum Act { run = 0, hop = 1, leap = 2 };

/// The course's state and its tick, independent of the agent interface (tests drive it).
struct Sim {
  double x = 0, y = Constants::platform_height, vx = 0, vy = 0;
  std::array<Enemy, 2> enemies{Enemy{0}, Enemy{1}};
  bool noise = true;  ///< the runner's and enemies' noise (off: deterministic, for tests)
  hympo::Rng rng;
  pamdp_support::TickHook on_tick;  ///< called after each tick of act() (a recording's frames)

  void reset() {
    x = 0;
    y = Constants::platform_height;
    vx = vy = 0;
    for (auto& e : enemies) e.reset();
  }
  static Box platform_box(int k) { return {Constants::left(k), 0.0, Constants::width[k], Constants::platform_height}; }
  bool on_platforms() const {
    for (int k = 0; k < 3; ++k) {
      const Box b = platform_box(k);
      if (-Constants::size_x <= x - b.x && x - b.x <= b.w && y - b.y == b.h) return true;
    }
    return false;
  }
  /// The enemy of the platform the runner is over (the second one past the first gap's start).
  int enemy_index() const { return x > Constants::left(1) ? 1 : 0; }

  /// An impulse (ax, ay) for one tick, with the runner's noise and speed limits.
  void push(double ax, double ay) {
    ax = std::clamp(ax, -Constants::max_ddx, Constants::max_ddx);
    ay = std::clamp(ay, -Constants::max_ddy, Constants::max_ddy);
    vx += ax * Constants::dt;
    vy += ay * Constants::dt;
    if (noise) vx -= std::abs(rng.normal() * Constants::runner_noise * Constants::dt);
    vx = std::clamp(vx, 0.0, Constants::max_dx);
    vy = std::clamp(vy, -Constants::max_dy, Constants::max_dy);
  }
  /// A jump aimed at covering `dist` with vertical push `up`.
  void jump(double dist, double up) {
    const double airtime = 2.0 * up / Constants::gravity + 1.0;
    double ddx = std::clamp(dist / airtime - vx, -Constants::max_ddx, Constants::max_dy - up);
    double ddy = up;
    if (noise) {
      ddx -= std::abs(rng.normal() * Constants::jump_noise);
      ddy -= std::abs(rng.normal() * Constants::jump_noise);
    }
    push(ddx / Constants::dt, ddy / Constants::dt);
  }
  /// Pushes the runner out of a platform it sank into (along the axis of least overlap).
  void separate(const Box& b) {
    const double pre_x = b.x - Constants::size_x, pre_y = b.y - Constants::size_y;
    const double post_x = b.x + b.w, post_y = b.y + b.h;
    double nx = x, ny = y;
    if (x < b.x)
      nx = pre_x;
    else if (x > post_x - Constants::size_x)
      nx = post_x;
    if (y < b.y)
      ny = pre_y;
    else if (y > post_y - Constants::size_y)
      ny = post_y;
    if (nx == x || (ny != y && std::abs(x - nx) >= std::abs(y - ny))) {
      vy = 0;
      y = ny;
    } else {
      vx = 0;
      x = nx;
    }
  }

  struct Tick {
    bool over = false;  ///< the episode ends (goal, gap or enemy)
    bool goal = false;
  };
  /// One tick of action `a` with parameter `p` (in the domain's units).
  Tick tick(Act a, double p) {
    if (on_platforms()) {
      if (a == run)
        push(p / Constants::dt, 0.0);
      else
        jump(p, a == hop ? Constants::hop_push : Constants::leap_push);
    } else {
      push(0.0, -Constants::gravity);  // falling: gravity, unscaled by DT
    }
    if (on_platforms()) vx = std::clamp(vx, 0.0, Constants::max_dx_ground);
    const int e = enemy_index();
    x = std::clamp(x + vx * Constants::dt, 0.0, Constants::total_width);
    y += vy * Constants::dt;
    vx *= Constants::decay;
    enemies[static_cast<std::size_t>(e)].tick(rng, noise);
    for (int k = 0; k < 3; ++k) {
      const Box b = platform_box(k);
      if (b.overlaps(x, y, Constants::size_x, Constants::size_y)) {
        separate(b);
        vx = 0;
      }
    }
    Tick t;
    t.over = y < Constants::platform_height;  // below the platforms' top: in a gap
    for (const auto& en : enemies) {
      const Box eb{en.x, Constants::platform_height, Constants::size_x, Constants::size_y};
      if (eb.overlaps(x, y, Constants::size_x, Constants::size_y)) t.over = true;
    }
    if (x >= Constants::right(2)) t.over = t.goal = true;
    return t;
  }

  struct Outcome {
    double reward = 0;
    bool over = false, goal = false;
    int ticks = 0;
  };
  /// One parameterised action, ticked until it is over: run for 1 s, a jump until the runner
  /// stands on a platform again; the reward is the distance moved over the course's length.
  Outcome act(Act a, double p) {
    const double x0 = x;
    Outcome o;
    double left = 1.0;
    bool going = true;
    while (going) {
      const Tick t = tick(a, p);
      on_tick();
      ++o.ticks;
      if (a == run) {
        left -= Constants::dt;
        going = left > 0;
      } else {
        going = !on_platforms();
      }
      if (t.over) {
        o.over = true;
        o.goal = t.goal;
        going = false;
      }
      if (o.ticks > 100000) break;  // a jump that never lands cannot happen; a guard all the same
    }
    o.reward = (std::min(x, Constants::right(2)) - x0) / Constants::right(2);
    return o;
  }

  hympo::VectorX observation() const {
    const Enemy& en = enemies[static_cast<std::size_t>(enemy_index())];
    const int k = x < Constants::left(1) ? 0 : x < Constants::left(2) ? 1 : 2;
    const double w1 = Constants::width[k], w2 = k < 2 ? Constants::width[k + 1] : 0.0;
    const double g = k < 2 ? Constants::gap[k] : 0.0;
    const double widest = 275.0, widest_gap = 235.0;
    hympo::VectorX o(9);
    o << static_cast<float>((x + Constants::size_x) / (Constants::total_width + Constants::size_x)),
        static_cast<float>(vx / Constants::max_dx), static_cast<float>(en.x / Constants::total_width),
        static_cast<float>((en.dx + Constants::enemy_speed) / (2 * Constants::enemy_speed)),
        static_cast<float>(w1 / widest), static_cast<float>(w2 / widest), static_cast<float>(g / widest_gap),
        static_cast<float>(Constants::left(k) / Constants::total_width), 0.0f;
    return o;
  }
};

/// The hympo environment.
class Platform {
 public:
  using action_space = hympo::HybridSpace<hympo::Continuous<3>, hympo::Categorical<3>>;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "platform";
    s.observation_dims = 9;
    s.action_low = hympo::VectorX::Constant(3, -1.0f);
    s.action_high = hympo::VectorX::Constant(3, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    sim_.rng = rng.split();
    sim_.reset();
    actions_ = 0;
    goal_ = false;
    return {hympo::StepType::first, 0.0, 1.0, sim_.observation()};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    last_ = a;
    const int k = a.discrete[0];
    const double u = std::clamp(static_cast<double>(a.continuous(k)), -1.0, 1.0);
    const auto o = sim_.act(static_cast<Act>(k), (u + 1.0) / 2.0 * Constants::param_max[k]);
    ++actions_;
    goal_ = o.goal;
    hympo::TimeStep ts{hympo::StepType::mid, o.reward, 1.0, sim_.observation()};
    if (o.over) {
      ts.type = hympo::StepType::last;
      ts.discount = 0.0;
    } else if (actions_ >= Constants::action_limit) {
      ts.type = hympo::StepType::last;  // time limit: discount stays 1
    }
    return ts;
  }
  bool reached_goal() const { return goal_; }
  Sim& sim() { return sim_; }
  const Sim& sim() const { return sim_; }
  /// The action of the last step (a recording's channels).
  const hympo::Action<action_space>& last_action() const { return last_; }

 private:
  Sim sim_;
  hympo::Action<action_space> last_;
  int actions_ = 0;
  bool goal_ = false;
};

}  // namespace platform
