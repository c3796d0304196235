// SPDX-License-Identifier: Apache-2.0
// Hard Goal: HyAR's split of each shot into five sub-ranges, by hand; and Goal's simulator,
// reward and ends unchanged: the same seed and the same shots (one written as Hard Goal's
// sub-range actions) give the same episodes, including a scripted policy that scores.
#include "hard_goal.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "goal.hpp"
#include "recording.hpp"

using namespace goal;

TEST_CASE("Hard Goal: shot j maps its parameter into HyAR's j-th interval, reversed") {
  CHECK(HardGoal::scaled_shot(0, -1.0) == Approx(-0.6));
  CHECK(HardGoal::scaled_shot(0, 1.0) == Approx(-1.0));
  CHECK(HardGoal::scaled_shot(1, 0.0) == Approx(-0.4));
  CHECK(HardGoal::scaled_shot(2, -1.0) == Approx(0.2));  // HyAR's [0.2, 0.2]: always 0.2
  CHECK(HardGoal::scaled_shot(2, 1.0) == Approx(0.2));
  CHECK(HardGoal::scaled_shot(3, 0.0) == Approx(0.4));
  CHECK(HardGoal::scaled_shot(4, -1.0) == Approx(1.0));
  CHECK(HardGoal::scaled_shot(4, 3.0) == Approx(0.6));  // clamped to u = 1
  hympo::VectorX u = hympo::VectorX::Zero(12);
  u(2) = 1.0f;    // shot-left 0's parameter
  u(11) = -1.0f;  // shot-right 4's
  const auto [a1, y1] = HardGoal::shot(1, u);
  CHECK(a1 == shoot_left);
  CHECK(y1 == Approx(Ranges::map(2, -1.0)));
  const auto [a10, y10] = HardGoal::shot(10, u);
  CHECK(a10 == shoot_right);
  CHECK(y10 == Approx(Ranges::map(3, 1.0)));
  CHECK(HardGoal::shot(0, u).first == kick_to);
}

TEST_CASE("Hard Goal is Goal with the shots relabelled: the same seed and shots give the same episodes") {
  // The scripted policy of goal_rules.test.cpp: kick-to (0, 0), then a shot 5 from the centre
  // on the side away from the keeper. 5 / 7.01 of the scaled range lies in interval 4 (and its
  // mirror in interval 0): u = (0.713 - 0.8) / -0.2 there.
  for (const std::uint64_t seed : {1, 2}) {
    Goal goal_env;
    HardGoal hard;
    hympo::Rng rg(seed), rh(seed);
    int goals = 0, same = 0;
    for (int ep = 0; ep < 200; ++ep) {
      hympo::TimeStep tg = goal_env.reset(rg), th = hard.reset(rh);
      bool identical = tg.observation == th.observation;
      for (int k = 0; !tg.last() && !th.last(); ++k) {
        hympo::Action<Goal::action_space> ag;
        hympo::Action<HardGoal::action_space> ah;
        ag.continuous = hympo::VectorX::Zero(4);
        ah.continuous = hympo::VectorX::Zero(12);
        if (k == 0) {
          ag.discrete[0] = kick_to;
          ah.discrete[0] = 0;
          ag.continuous(0) = ah.continuous(0) = -1.0f;
        } else {
          const Sim& s = goal_env.sim();
          const double scaled = (s.keeper.pos.y > s.ball.pos.y ? -5.0 : 5.0) / 7.01;
          ag.discrete[0] = shoot_right;
          ag.continuous(3) = static_cast<float>(scaled);
          const int j = scaled > 0 ? 4 : 0;
          const double m = (hard_goal_intervals[j][0] - hard_goal_intervals[j][1]) / 2;
          const double o = hard_goal_intervals[j][0] - m;
          ah.discrete[0] = 6 + j;
          ah.continuous(7 + j) = static_cast<float>((scaled - o) / m);
        }
        tg = goal_env.step(ag);
        th = hard.step(ah);
        identical = identical && tg.observation.isApprox(th.observation, 1e-5f) && tg.reward == Approx(th.reward) &&
                    tg.type == th.type;
      }
      same += identical && goal_env.scored() == hard.scored() ? 1 : 0;
      goals += hard.scored() ? 1 : 0;
    }
    INFO("seed " << seed << ": " << goals << " goals of 200");
    CHECK(same == 200);
    CHECK(goals > 40);  // about a third, as in Goal (goal_rules.test.cpp)
  }
}

TEST_CASE("The tick hook sees every tick of an action, and a copied simulator does not carry it", "[goal][recording]") {
  goal::Goal env;
  hympo::Rng rng(3);
  env.reset(rng);
  int ticks = 0;
  env.sim().on_tick.f = [&] { ++ticks; };
  // A kick-to back to the half-way line: the ball rolls for many ticks before the player
  // reaches it again.
  hympo::Action<goal::Goal::action_space> a;
  a.discrete[0] = goal::kick_to;
  a.continuous << -1.0f, 0.0f, 0.0f, 0.0f;
  goal::Sim copy = env.sim();
  const goal::Outcome o = goal::perform(copy, goal::kick_to, {0.0, 0.0}, 0.0);
  CHECK(ticks == 0);  // the copy's ticks are not observed
  CHECK(o.ticks > 5);
  env.step(a);
  CHECK(ticks == o.ticks);  // the same action from the same state: as many ticks, each observed
  env.sim().on_tick.f = nullptr;
  CHECK(env.last_action().continuous(0) == -1.0f);
}

TEST_CASE("A recorded Goal episode has a frame per simulator tick plus the first, and the episode's return",
          "[goal][recording]") {
  // The scripted kick-to (0, 0) then a shot, twice from the same seed: once counting ticks with
  // the hook, once recorded. The recording's frames and return must match the count and the sum.
  auto play = [](goal::Goal& env, auto&& each_step) {
    hympo::Rng rng(17);
    hympo::TimeStep ts = env.reset(rng);
    double ret = 0;
    for (int k = 0; !ts.last(); ++k) {
      hympo::Action<goal::Goal::action_space> a;
      a.discrete[0] = k == 0 ? goal::kick_to : goal::shoot_right;
      a.continuous << -1.0f, 0.0f, 0.0f, 0.7f;
      ts = env.step(a);
      ret += ts.reward;
      each_step(ts);
    }
    return ret;
  };
  goal::Goal counted;
  int ticks = 0, steps = 0;
  counted.sim().on_tick.f = [&] { ++ticks; };
  const double ret = play(counted, [&](const hympo::TimeStep&) { ++steps; });
  REQUIRE(steps >= 2);
  goal::Goal recorded;
  std::string json;
  {
    pamdp_recording::PamdpRecorder<goal::Goal> rec(recorded, "", 1);
    rec.begin_episode();
    const double ret2 = play(recorded, [&](const hympo::TimeStep& ts) { rec.after_step(ts.reward); });
    CHECK(ret2 == ret);
    json = rec.recording().json();
  }
  CHECK(json.find("\"frames\": " + std::to_string(ticks + 1) + ",") != std::string::npos);
  char r[32];
  std::snprintf(r, sizeof r, "%.6g", ret);
  CHECK(json.find(std::string("\"return\": ") + r) != std::string::npos);
  CHECK_FALSE(static_cast<bool>(recorded.sim().on_tick.f));  // the recorder removed its hook
}
