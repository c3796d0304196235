// SPDX-License-Identifier: Apache-2.0
// Moving and Sliding: the three actions' kinematics by hand, the reward and the episode's ends,
// and a scripted policy (turn at rest, accelerate, coast, break) that stops inside the target
// in most episodes of both, beside random actions that almost never do.
#include "moving.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "recording.hpp"

using namespace moving;

namespace {
hympo::Action<Moving::action_space> act(int k, float a = 0, float r = 0) {
  hympo::Action<Moving::action_space> x;
  x.discrete[0] = k;
  x.continuous(0) = a;
  x.continuous(1) = r;
  return x;
}
constexpr double pi = Constants::pi;

/// Turn (at rest) to face the target, accelerate to a cruising speed, break when the distance
/// left is what breaking takes (dt x the sum of the decreasing speeds) or when no longer
/// heading for the target, and start again from rest.
template <class T>
hympo::Action<Moving::action_space> script(T& env) {
  Body& b = env.body();
  const hympo::VectorX o = env.observation();
  const double dx = o(5) - b.x, dy = o(6) - b.y, d = std::hypot(dx, dy);
  double e = std::atan2(dy, dx) - b.theta;
  while (e > pi) e -= 2 * pi;
  while (e < -pi) e += 2 * pi;
  if (b.speed == 0) {
    if (d < Constants::target_radius * 0.5) return act(brake);  // stopped inside: a break ends it
    if (std::abs(e) > 1e-3) return act(turn, 0, static_cast<float>(std::clamp(e / Constants::max_turn, -1.0, 1.0)));
  }
  double stop = 0;  // distance covered while breaking from the current speed to rest
  for (double s = b.speed - Constants::break_value; s > 0; s -= Constants::break_value) stop += Constants::dt * s;
  const double along = b.sliding ? std::cos(std::atan2(dy, dx) - b.phi) : std::cos(e);  // heading for it?
  if (b.speed > 0 && (stop >= d - 0.02 || along < 0.9)) return act(brake);
  if (b.speed < 5.0) return act(accelerate, 1.0f);
  return act(accelerate, 0.0f);  // coast
}

template <class T>
double success(int episodes, bool scripted) {
  T env;
  hympo::Rng rng(5), pick(6);
  int n = 0;
  for (int e = 0; e < episodes; ++e) {
    hympo::TimeStep ts = env.reset(rng);
    while (!ts.last()) {
      ts = env.step(scripted ? script(env)
                             : act(static_cast<int>(pick.uniform_int(3)), static_cast<float>(pick.uniform(0.0, 1.0)),
                                   static_cast<float>(pick.uniform(-1.0, 1.0))));
    }
    n += env.reached_goal() ? 1 : 0;
  }
  return static_cast<double>(n) / episodes;
}
}  // namespace

TEST_CASE("accelerate, turn and break move the agent by 0.005 x its velocity") {
  Body b;
  b.accelerate(0.5);  // heading 0: speed 0.5, then a step of 0.0025
  CHECK(b.speed == 0.5);
  CHECK(b.x == Approx(0.0025));
  b.turn(pi / 2);  // Moving: the agent moves along its new heading
  CHECK(b.theta == Approx(pi / 2));
  CHECK(b.y == Approx(0.0025));
  CHECK(b.x == Approx(0.0025));
  b.brake();
  CHECK(b.speed == Approx(0.4));
  b.turn(-pi);  // the heading wraps into [0, 2 pi), as Python's %
  CHECK(b.theta == Approx(3 * pi / 2));
  b.speed = 0.05;
  b.brake();
  CHECK(b.speed == 0.0);
}

TEST_CASE("Sliding: a push adds to the velocity as a vector, the velocity keeps its direction through a turn") {
  Body b;
  b.sliding = true;
  b.accelerate(0.5);
  CHECK(b.phi == Approx(0.0).margin(1e-12));
  b.turn(pi / 2);  // the heading turns; the agent still slides along x
  CHECK(b.x == Approx(0.005));
  CHECK(b.y == Approx(0.0).margin(1e-12));
  b.accelerate(0.5);  // (0.5, 0) + (0, 0.5)
  CHECK(b.speed == Approx(std::sqrt(0.5)));
  CHECK(b.phi == Approx(pi / 4));
  b.speed = 0.05;
  b.brake();  // stopped: the velocity's direction becomes the heading
  CHECK(b.phi == Approx(pi / 2));
}

TEST_CASE("the reward: distance gained - 0.001, +1 for a stop inside the target, -1 off the field or after 200 steps") {
  Moving env;
  hympo::Rng rng(1);
  env.reset(rng);
  env.set_target(0.5, 0.0);
  Body& b = env.body();
  b = Body{};
  b.x = 0.45;
  b.speed = 0.05;
  hympo::TimeStep ts = env.step(act(brake));  // stops at once, 0.05 from the centre
  CHECK(ts.type == hympo::StepType::last);
  CHECK(ts.discount == 0.0);
  CHECK(ts.reward == Approx(1.0 - 0.001));
  CHECK(env.reached_goal());
  env.reset(rng);
  env.set_target(0.5, 0.0);
  env.body() = Body{};
  env.body().x = 0.99;
  env.body().speed = 4.0;
  ts = env.step(act(accelerate, 0.0f));  // 0.99 + 0.02: off the field
  CHECK(ts.type == hympo::StepType::last);
  CHECK(ts.reward == -1.0);
  CHECK_FALSE(env.reached_goal());
  ts = env.reset(rng);
  int steps = 0;
  while (!ts.last()) {
    ts = env.step(act(turn, 0.0f, 0.0f));  // at rest, turning by 0: never ends on its own
    ++steps;
  }
  CHECK(steps == 201);
  CHECK(ts.reward == -1.0);
  CHECK(ts.observation(9) == Approx(201.0f / 200.0f));
}

TEST_CASE("a scripted policy stops inside the target in most episodes of Moving and Sliding, random actions do not") {
  const double m = success<Moving>(300, true), s = success<Sliding>(300, true);
  const double rm = success<Moving>(300, false), rs = success<Sliding>(300, false);
  INFO("scripted: moving " << m << ", sliding " << s << "; random: moving " << rm << ", sliding " << rs);
  CHECK(m >= 0.9);
  CHECK(s >= 0.9);
  CHECK(rm < 0.1);
  CHECK(rs < 0.1);
  WARN("Moving / Sliding success, scripted " << m << " / " << s << ", random " << rm << " / " << rs);
}

TEST_CASE("a Moving recording holds a frame per step, the agent and the target where the task has them") {
  Moving env;
  hympo::Rng rng(11);
  hympo::TimeStep ts = env.reset(rng);
  pamdp_recording::PamdpRecorder<Moving> rec(env, "", 1);
  rec.begin_episode();
  int steps = 0;
  double ret = 0;
  while (!ts.last()) {
    ts = env.step(script(env));
    ret += ts.reward;
    rec.after_step(ts.reward);
    ++steps;
  }
  REQUIRE(env.reached_goal());
  const std::string json = rec.recording().json();
  CHECK(json.find("\"frames\": " + std::to_string(steps + 1) + ",") != std::string::npos);
  CHECK(json.find("\"choices\": [\"accelerate\", \"turn\", \"break\"]") != std::string::npos);
  // The last frame: the agent's pose (x, y, 0, the heading's quaternion), then the target's.
  char tail[160];
  std::snprintf(tail, sizeof tail, "%.6g, %.6g, 0, 1, 0, 0, 0]", env.target_x(), env.target_y());
  CHECK(json.find(tail) != std::string::npos);
  char agent[96];
  std::snprintf(agent, sizeof agent, "%.6g, %.6g, 0, %.6g", env.body().x, env.body().y, std::cos(env.body().theta / 2));
  CHECK(json.find(agent) != std::string::npos);
  char r[32];
  std::snprintf(r, sizeof r, "%.6g", ret);
  CHECK(json.find(std::string("\"return\": ") + r) != std::string::npos);
}
