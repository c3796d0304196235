// SPDX-License-Identifier: Apache-2.0
// Robot Soccer Goal's two kick-to rules: the benchmark's (the target (x, x), as gym-goal runs it)
// against our (x, y) variant, noise off and on; MP-DQN's three observation features by hand;
// determinism under both; and a scripted policy that scores under the benchmark's rule, to show
// it is solvable as modelled, and a search over the simulator that scores far more often
// with one kick-to than with none (goal.test.cpp: the dynamics tick by tick).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "goal.hpp"
#include "goal_search.hpp"

using namespace goal;

TEMPLATE_TEST_CASE("the same seed gives the same episode", "", Goal, GoalKickXY) {
  auto run = [](std::uint64_t seed) {
    TestType env;
    hympo::Rng rng(seed);
    hympo::TimeStep ts = env.reset(rng);
    double sum = 0;
    hympo::Rng pick(seed + 100);
    while (!ts.last()) {
      hympo::Action<typename TestType::action_space> a;
      a.continuous = hympo::VectorX::Zero(4);
      for (int i = 0; i < 4; ++i) a.continuous(i) = static_cast<float>(pick.uniform(-1.0, 1.0));
      a.discrete[0] = static_cast<int>(pick.uniform_int(3));
      ts = env.step(a);
      sum += ts.reward + env.sim().ball.pos.x;
    }
    return sum;
  };
  CHECK(run(4) == run(4));
  CHECK(run(4) != run(5));
}

TEST_CASE("the benchmark's kick-to aims at (x, x): its y parameter does nothing") {
  // From the quiet scene (player (5, 0) facing +x, ball at rest 1 ahead), kick-to x = 12: the
  // ball is sent towards (12, 12) - (5, 0) = (7, 12) from where it lies, whatever y says.
  for (const float y : {-1.0f, 0.0f, 1.0f}) {
    hympo::VectorX u(4);
    u << 12.0f / 20.0f - 1.0f, y, 0.0f, 0.0f;
    const Vec2 t = Goal::kick_target(u);
    CHECK(t.x == Approx(12.0).margin(1e-6));
    CHECK(t.y == Approx(12.0).margin(1e-6));
    const Vec2 xy = GoalKickXY::kick_target(u);
    CHECK(xy.y == Approx(15.0 * y).margin(1e-6));
    Sim s;  // the other tests' quiet scene: noise off, nothing near
    s.noise = false;
    s.player.pos = {5.0, 0.0};
    s.keeper.pos = {19.0, 12.0};
    s.ball.pos = {6.0, 0.0};
    REQUIRE(s.tick([&] { s.kick_to(t); }) == Sim::End::none);
    // The wanted acceleration 0.06 x (7, 12) = (0.42, 0.72) is within the ball's limits, and
    // the power it asks is given back exactly (noise off): after the tick's decay, 0.94 of it.
    CHECK(s.ball.vel.x == Approx(0.42 * 0.94).margin(1e-12));
    CHECK(s.ball.vel.y == Approx(0.72 * 0.94).margin(1e-12));
  }
}

TEST_CASE("noise off, one kick-to from the start never scores under the benchmark's rule, and does under (x, y)") {
  // Every start y in [-15, 15] by 0.5 (61) against every kick-to x in [0, 40] by 0.5 (81):
  // aimed at (x, x) the ball either stops short of the line or crosses it outside the posts.
  int reference_goals = 0, pairs = 0, xy_goals = 0;
  for (int i = 0; i <= 60; ++i) {
    const double y0 = -15.0 + 0.5 * i;
    for (int j = 0; j <= 80; ++j) {
      Sim s;
      s.noise = false;
      s.reset_at(y0);
      const double x = 0.5 * j;
      reference_goals += perform(s, kick_to, {x, x}, 0.0).end == Sim::End::goal ? 1 : 0;
      ++pairs;
    }
    // The variant's strike through the near post's inside (the test above, noise off).
    Sim s;
    s.noise = false;
    s.reset_at(y0);
    const double post = y0 >= 0 ? 7.0 : -7.0;
    xy_goals += perform(s, kick_to, {40.0, std::clamp(2.0 * post - y0, -15.0, 15.0)}, 0.0).end == Sim::End::goal;
  }
  CHECK(pairs == 4941);
  CHECK(reference_goals == 0);
  CHECK(xy_goals == 61);
}

TEST_CASE("the benchmark's observation adds MP-DQN's keeper-to-ball direction and keeper projection") {
  Goal env;
  hympo::Rng rng(9);
  const hympo::TimeStep ts = env.reset(rng);
  REQUIRE(env.spec().name == "goal");
  REQUIRE(env.spec().observation_dims == 17);
  REQUIRE(ts.observation.size() == 17);
  Sim& s = env.sim();
  const Vec2 d = s.ball.pos - s.keeper.pos;
  CHECK(ts.observation(14) == Approx((d.x / d.norm() + 1.0) / 2.0));
  CHECK(ts.observation(15) == Approx((d.y / d.norm() + 1.0) / 2.0));
  // At the reset the keeper stands on the line from the ball to the goal's centre, so the line
  // from the ball through the keeper meets the goal line at y = 0: (0 + 7.01) / 21.03 = 1/3.
  CHECK(ts.observation(16) == Approx(1.0 / 3.0).margin(1e-6));
  // By hand: ball (10, 2), keeper (15, 4): slope 0.4, the goal line at 2 + 0.4 x 10 = 6.
  s.ball.pos = {10.0, 2.0};
  s.keeper.pos = {15.0, 4.0};
  CHECK(s.keeper_projection() == Approx(6.0).margin(1e-12));
  s.keeper.pos = {15.0, 12.0};  // slope 2: 22, clipped to the wrapper's 14.02
  CHECK(s.keeper_projection() == Approx(14.02).margin(1e-12));
  s.keeper.pos = {10.0, 5.0};  // straight above the ball (the same x): the wrapper gives +7.01
  CHECK(s.keeper_projection() == Approx(7.01).margin(1e-12));
  s.keeper.pos = {10.0, -1.0};  // straight below: -7.01
  CHECK(s.keeper_projection() == Approx(-7.01).margin(1e-12));
  // The first 14 entries are goal-kick-xy's observation.
  GoalKickXY xy;
  hympo::Rng same(9);
  const hympo::TimeStep t2 = xy.reset(same);
  CHECK(t2.observation.size() == 14);
  CHECK((t2.observation - ts.observation.head(14)).cwiseAbs().maxCoeff() == 0.0f);
}

TEST_CASE(
    "the benchmark: a scripted kick-to (0, 0), then a shot away from the keeper, scores about a third of the time") {
  // The ball can only be sent along the diagonal under (x, x); kicked back towards the origin
  // it draws the keeper out of its goal area, and a shot 5 from the centre on the side away
  // from it then scores in 0.300 / 0.313 / 0.337 of 300 episodes (seeds 1 / 2 / 3). With the
  // binomial standard error about 0.027, 0.2 is over 3.5 of them below each. A shot straight
  // from the start never scores (the keeper has the time). The learned agents in the
  // literature reach 0.79 (MP-DQN) on this rule.
  for (const std::uint64_t seed : {1, 2, 3}) {
    Goal env, other;
    hympo::Rng rng(seed), other_rng(seed + 50);
    int goals = 0, straight = 0;
    for (int ep = 0; ep < 300; ++ep) {
      hympo::TimeStep ts = env.reset(rng);
      int k = 0;
      while (!ts.last()) {
        hympo::Action<Goal::action_space> a;
        a.continuous = hympo::VectorX::Zero(4);
        const Sim& s = env.sim();
        if (k == 0) {
          a.discrete[0] = kick_to;
          a.continuous(0) = -1.0f;  // x = 0: the target (0, 0)
          a.continuous(1) = 0.7f;   // ignored by the rule
        } else {
          a.discrete[0] = shoot_right;
          a.continuous(3) = static_cast<float>((s.keeper.pos.y > s.ball.pos.y ? -5.0 : 5.0) / 7.01);
        }
        ts = env.step(a);
        ++k;
      }
      goals += env.scored() ? 1 : 0;
      other.reset(other_rng);
      hympo::Action<Goal::action_space> shot;
      shot.continuous = hympo::VectorX::Zero(4);
      shot.discrete[0] = shoot_left;
      shot.continuous(2) = other.sim().keeper.pos.y > 0 ? -0.7f : 0.7f;
      CHECK(other.step(shot).last());
      straight += other.scored() ? 1 : 0;
    }
    CHECK(goals > 60);
    CHECK(straight == 0);
  }
}

TEST_CASE(
    "the benchmark: a search that may kick to (x, x) once before its shot scores far more often than one that may "
    "not") {
  // goal_search.hpp's search from the simulator's state. With no kick it can only shoot from
  // the half-way line, and the keeper has the time for every such shot. Allowed one kick-to,
  // it sends the ball back along the diagonal, which draws the keeper out, and then shoots:
  // 0.53 of 100 episodes at seed 4242 in the exploration that preceded this test (two
  // kick-tos: 0.74, hympo_goal_search). Over 40 episodes the binomial standard error at 0.5 is
  // 0.08, so 0.3 is 2.9 of them below; the shot-only search scored none of its 40.
  auto rate = [](int depth) {
    Search search;
    search.depth = depth;
    hympo::Rng rng(4242);
    int goals = 0;
    for (int ep = 0; ep < 40; ++ep) {
      Sim sim;
      sim.rng = rng.split();
      sim.reset();
      goals += search.play(sim) ? 1 : 0;
    }
    return goals / 40.0;
  };
  const double shot_only = rate(0), one_kick = rate(1);
  CHECK(shot_only <= 0.05);
  CHECK(one_kick >= 0.3);
}
