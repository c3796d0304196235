// SPDX-License-Identifier: Apache-2.0
// Recordings of the PAMDP tasks (include/hympo/io/recording.hpp) for the viewer: each task's
// planar scene, its bodies' poses after every simulator tick (a parameterised action lasts
// many: a frame per tick shows a jump's arc or a ball's roll, not only where each ended), and
// per tick the action in force (its choice and the continuous parameters as the agent sent
// them, in [-1, 1]) with the step's reward on the action's last tick.
//
// Platform: the three platforms, the runner and the two enemies (the domain's pixels, y up).
// Moving, Sliding and Hard Move: the field, the target and the agent (a frame per step: no ticks).
// Robot Soccer Goal and Hard Goal: the half pitch (x from the half-way line at 0 to the goal
// line at 20, y in [-15, 15]), the goal area and the goal mouth, the player, the keeper and
// the ball (the domain's units; one tick is shown as 0.05 s, the domain has no time unit).
//
// `PamdpRecorder` hooks into a task's simulator (tick_hook.hpp) for the length of an
// evaluation and reads its state only, so the evaluation's figures do not change.
#pragma once

#include <hympo/core/error.hpp>
#include <hympo/io/recording.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "goal.hpp"
#include "hard_goal.hpp"
#include "hard_move.hpp"
#include "moving.hpp"
#include "platform.hpp"

namespace pamdp_recording {

using hympo::rec::Channels;
using hympo::rec::Pose;
using hympo::rec::Scene;
using hympo::rec::Shape;

/// A planar pose: (x, y) and the rotation `angle` about z.
inline Pose planar(double x, double y, double angle = 0.0) {
  Pose p;
  p.pos = {x, y, 0.0};
  p.quat = {std::cos(angle / 2), 0.0, 0.0, std::sin(angle / 2)};
  return p;
}
inline Shape rect(double x0, double y0, double x1, double y1, std::array<double, 4> color, int body, double z) {
  Shape s;
  s.type = "polygon";
  s.points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  s.color = color;
  s.body = body;
  s.pos = {0.0, 0.0, z};  // the layer: later shapes above earlier ones
  return s;
}
inline Shape disc(double r, std::array<double, 4> color, int body, double z) {
  Shape s;
  s.type = "circle";
  s.size = {r, 0.0, 0.0};
  s.color = color;
  s.body = body;
  s.pos = {0.0, 0.0, z};
  return s;
}

// --- Platform -----------------------------------------------------------------------------

inline Scene scene(const platform::Platform&) {
  using C = platform::Constants;
  Scene s;
  s.name = "platform";
  s.planar = true;
  s.bodies = {"runner", "enemy 1", "enemy 2"};
  for (int k = 0; k < 3; ++k)
    s.shapes.push_back(rect(C::left(k), 0.0, C::right(k), C::platform_height, {0.45, 0.4, 0.35, 1}, -1, 0.0));
  s.shapes.push_back(rect(0, 0, C::size_x, C::size_y, {0.3, 0.55, 0.85, 1}, 0, 0.2));
  for (int e = 1; e <= 2; ++e) s.shapes.push_back(rect(0, 0, C::size_x, C::size_y, {0.85, 0.3, 0.25, 1}, e, 0.1));
  return s;
}
inline Channels channels(const platform::Platform&) {
  return {{"run dx", "hop dx", "leap dx"}, {{"action", {"run", "hop", "leap"}}}, {"runner x"}};
}
inline void poses(const platform::Platform& t, std::vector<Pose>& out) {
  const auto& s = t.sim();
  out = {planar(s.x, s.y), planar(s.enemies[0].x, platform::Constants::platform_height),
         planar(s.enemies[1].x, platform::Constants::platform_height)};
}
inline void signals(const platform::Platform& t, std::vector<double>& out) { out = {t.sim().x}; }
inline constexpr double tick_dt(const platform::Platform&) { return platform::Constants::dt; }
inline pamdp_support::TickHook& hook(platform::Platform& t) { return t.sim().on_tick; }

// --- Robot Soccer Goal and Hard Goal -------------------------------------------------------

inline Scene goal_scene(const std::string& name) {
  using C = goal::Constants;
  const double L = C::half_length, W = C::half_width, h = C::goal_width / 2;
  Scene s;
  s.name = name;
  s.planar = true;
  s.bodies = {"player", "keeper", "ball"};
  s.shapes.push_back(rect(0.0, -W, L, W, {0.25, 0.55, 0.3, 1}, -1, 0.0));
  s.shapes.push_back(rect(L - C::goal_area_length, -C::goal_area_width / 2, L, C::goal_area_width / 2,
                          {0.3, 0.62, 0.35, 1}, -1, 0.01));
  s.shapes.push_back(rect(L, -h, L + C::goal_depth, h, {0.85, 0.85, 0.85, 1}, -1, 0.02));
  s.shapes.push_back(disc(goal::player_body.size, {0.3, 0.55, 0.95, 1}, 0, 0.1));
  s.shapes.push_back(disc(goal::player_body.size, {0.9, 0.75, 0.2, 1}, 1, 0.1));
  s.shapes.push_back(disc(goal::ball_body.size, {0.97, 0.97, 0.97, 1}, 2, 0.2));
  // The players' headings: a short bar from the centre.
  for (int b = 0; b < 2; ++b) {
    Shape bar = rect(0.0, -0.12, goal::player_body.size, 0.12, {0.1, 0.1, 0.15, 1}, b, 0.15);
    s.shapes.push_back(bar);
  }
  return s;
}
inline void goal_poses(const goal::Sim& s, std::vector<Pose>& out) {
  out = {planar(s.player.pos.x, s.player.pos.y, s.player.orientation),
         planar(s.keeper.pos.x, s.keeper.pos.y, s.keeper.orientation), planar(s.ball.pos.x, s.ball.pos.y)};
}

template <goal::KickRule R>
Scene scene(const goal::GoalTask<R>&) {
  return goal_scene(goal::GoalTask<R>::name);
}
template <goal::KickRule R>
Channels channels(const goal::GoalTask<R>&) {
  return {{"kick-to x", "kick-to y", "shoot-left y", "shoot-right y"},
          {{"action", {"kick-to", "shoot-left", "shoot-right"}}},
          {"ball speed"}};
}
template <goal::KickRule R>
void poses(const goal::GoalTask<R>& t, std::vector<Pose>& out) {
  goal_poses(t.sim(), out);
}
template <goal::KickRule R>
void signals(const goal::GoalTask<R>& t, std::vector<double>& out) {
  out = {t.sim().ball.vel.norm()};
}
template <goal::KickRule R>
constexpr double tick_dt(const goal::GoalTask<R>&) {
  return 0.05;
}
template <goal::KickRule R>
pamdp_support::TickHook& hook(goal::GoalTask<R>& t) {
  return t.sim().on_tick;
}

inline Scene scene(const goal::HardGoal&) { return goal_scene("hard-goal"); }
inline Channels channels(const goal::HardGoal&) {
  Channels c;
  c.continuous = {"kick-to x", "kick-to y"};
  hympo::rec::Channels::Categorical action{"action", {"kick-to"}};
  for (const char* side : {"left", "right"})
    for (int j = 1; j <= 5; ++j) {
      c.continuous.push_back(std::string("shoot-") + side + " " + std::to_string(j) + " y");
      action.choices.push_back(std::string("shoot-") + side + " " + std::to_string(j));
    }
  c.categorical = {action};
  c.signals = {"ball speed"};
  return c;
}
inline void poses(const goal::HardGoal& t, std::vector<Pose>& out) { goal_poses(t.sim(), out); }
inline void signals(const goal::HardGoal& t, std::vector<double>& out) { out = {t.sim().ball.vel.norm()}; }
inline constexpr double tick_dt(const goal::HardGoal&) { return 0.05; }
inline pamdp_support::TickHook& hook(goal::HardGoal& t) { return t.sim().on_tick; }

// Moving and Sliding: the square field, the target (a body: it moves between episodes) and the
// agent with its heading; one frame per step (no ticks: an action acts once).
template <bool S>
Scene scene(const moving::Task<S>&) {
  Scene s;
  s.name = S ? "sliding" : "moving";
  s.planar = true;
  s.bodies = {"agent", "target"};
  const double f = moving::Constants::field;
  s.shapes.push_back(rect(-f, -f, f, f, {0.18, 0.2, 0.24, 1}, -1, -0.01));
  s.shapes.push_back(disc(moving::Constants::target_radius, {0.3, 0.62, 0.35, 1}, 1, 0.0));
  s.shapes.push_back(disc(0.04, {0.3, 0.55, 0.95, 1}, 0, 0.1));
  s.shapes.push_back(rect(0.0, -0.008, 0.07, 0.008, {0.95, 0.95, 0.95, 1}, 0, 0.15));  // the heading
  return s;
}
template <bool S>
Channels channels(const moving::Task<S>&) {
  return {{"accelerate a", "turn r"}, {{"action", {"accelerate", "turn", "break"}}}, {"speed"}};
}
template <bool S>
void poses(const moving::Task<S>& t, std::vector<Pose>& out) {
  out = {planar(t.body().x, t.body().y, t.body().theta), planar(t.target_x(), t.target_y())};
}
template <bool S>
void signals(const moving::Task<S>& t, std::vector<double>& out) {
  out = {t.body().speed};
}
template <bool S>
constexpr double tick_dt(const moving::Task<S>&) {
  return moving::Constants::dt;
}

// Hard Move(n): the agent, the target (a body) and the square the two start in; a frame per step,
// a track per actuator (off, on), the push's parameter and the distance to the target.
template <int N>
Scene scene(const hard_move::HardMove<N>&) {
  Scene s;
  s.name = "hard-move-" + std::to_string(N);
  s.planar = true;
  s.bodies = {"agent", "target"};
  s.shapes.push_back(rect(-1.0, -1.0, 1.0, 1.0, {0.18, 0.2, 0.24, 1}, -1, -0.01));
  s.shapes.push_back(disc(hard_move::Constants::target_radius, {0.3, 0.62, 0.35, 1}, 1, 0.0));
  s.shapes.push_back(disc(0.05, {0.3, 0.55, 0.95, 1}, 0, 0.1));
  return s;
}
template <int N>
Channels channels(const hard_move::HardMove<N>&) {
  Channels c{{"push"}, {}, {"distance"}};
  for (int i = 0; i < N; ++i) c.categorical.push_back({"actuator " + std::to_string(i), {"off", "on"}});
  return c;
}
template <int N>
void poses(const hard_move::HardMove<N>& t, std::vector<Pose>& out) {
  const auto p = t.positions();
  out = {planar(p[0], p[1]), planar(p[2], p[3])};
}
template <int N>
void signals(const hard_move::HardMove<N>& t, std::vector<double>& out) {
  out = {t.distance()};
}
template <int N>
constexpr double tick_dt(const hard_move::HardMove<N>&) {
  return hard_move::Constants::dt;
}

/// A task with a scene here (a simulator with ticks also has hook(t)).
template <class Task>
concept Recordable = requires(Task& t, std::vector<Pose>& p) {
  scene(t);
  poses(t, p);
};

/// The recorder of an evaluation that records nothing.
struct NoRecorder {
  void begin_episode() {}
  void after_step(double) {}
};

/// Records the first `episodes` episodes of an evaluation of `task` (the innermost task under
/// any wrappers) into `path`: begin_episode() at each reset, after_step() after each step,
/// save() at the end. The hook is removed when the recorder goes.
template <Recordable Task>
class PamdpRecorder {
 public:
  PamdpRecorder(Task& task, std::string path, int episodes)
      : task_(task), path_(std::move(path)), limit_(episodes), rec_(scene(task), channels(task), tick_dt(task)) {
    if constexpr (requires { hook(task_); })
      hook(task_).f = [this] {
        if (!on_) return;
        ticks_.emplace_back();
        poses(task_, ticks_.back());
        signals(task_, sig_);
        tick_signals_.push_back(sig_);
      };
  }
  PamdpRecorder(const PamdpRecorder&) = delete;
  PamdpRecorder& operator=(const PamdpRecorder&) = delete;
  ~PamdpRecorder() {
    if constexpr (requires { hook(task_); }) hook(task_).f = nullptr;
  }

  /// After a reset: starts the next episode while fewer than `episodes` are recorded.
  void begin_episode() {
    on_ = started_ < limit_;
    if (!on_) return;
    ++started_;
    rec_.begin_episode();
    poses(task_, frame_);
    rec_.frame(frame_);
    ticks_.clear();
    tick_signals_.clear();
  }
  /// After a step with reward `reward`: one recorded step per tick it took, the action held,
  /// the reward on the last (a step the domain scores without simulating gets one frame).
  void after_step(double reward) {
    if (!on_) return;
    const auto& a = task_.last_action();
    cont_.assign(a.continuous.data(), a.continuous.data() + a.continuous.size());
    choices_.assign(a.discrete.begin(), a.discrete.end());
    if (ticks_.empty()) {
      poses(task_, frame_);
      ticks_.push_back(frame_);
      signals(task_, sig_);
      tick_signals_.push_back(sig_);
    }
    for (std::size_t i = 0; i < ticks_.size(); ++i) {
      rec_.step(i + 1 == ticks_.size() ? reward : 0.0, cont_, choices_, tick_signals_[i]);
      rec_.frame(ticks_[i]);
    }
    ticks_.clear();
    tick_signals_.clear();
  }
  void save() const { rec_.save(path_); }
  const hympo::rec::Recording& recording() const { return rec_; }

 private:
  Task& task_;
  std::string path_;
  int limit_, started_ = 0;
  bool on_ = false;
  hympo::rec::Recording rec_;
  std::vector<std::vector<Pose>> ticks_;
  std::vector<std::vector<double>> tick_signals_;
  std::vector<Pose> frame_;
  std::vector<double> cont_, sig_;
  std::vector<int> choices_;
};

}  // namespace pamdp_recording
