// SPDX-License-Identifier: Apache-2.0
// The arm-lift model: a scripted grasp lifts and holds the cube (and the wrist sensor reads its
// weight), pushing into the floor trips the force limit, the reward terms, determinism.
#include <catch2/catch.hpp>

#include <hympo/meta/meta.hpp>

#include <cmath>

#include "arm.hpp"
#include "arm_lift.hpp"
#include "tolerance.hpp"

using arm_lift::ArmLift;

namespace {
hympo::Action<ArmLift::action_space> cmd(double vx, double vy, double vz, double yaw, double grip) {
  hympo::Action<ArmLift::action_space> a;
  a.continuous << static_cast<float>(vx), static_cast<float>(vy), static_cast<float>(vz), static_cast<float>(yaw),
      static_cast<float>(grip);
  return a;
}
}  // namespace

TEST_CASE("ArmLift: a scripted descend-close-lift holds the cube, and the wrist reads its weight", "[arm_lift]") {
  ArmLift env;
  // The hand 15 cm above the cube's centre line, aligned with it, gripper open.
  env.reset_to({0.02, -0.01, 0.17}, 0.0, 0.08, {0.02, -0.01, 0}, 0.0);
  CHECK(env.reward() > 0);
  CHECK_FALSE(env.grasp());
  hympo::TimeStep ts;
  // Descend until the pinch point is at the cube's centre (0.07 m/s = 3.5 mm per step).
  int k = 0;
  while (env.pinch().z > 0.025 + 0.002 && k++ < 200) ts = env.step(cmd(0, 0, -1, 0, 1));
  REQUIRE(ts.type != hympo::StepType::last);
  const double reach_before = env.reach_reward();
  CHECK(reach_before > 0.95);
  for (int i = 0; i < 20; ++i) ts = env.step(cmd(0, 0, 0, 0, -1));  // close: 1 s
  CHECK(env.grasp());
  CHECK_FALSE(env.held());  // gripped, but the cube still stands on the floor
  CHECK_THAT(env.opening(), tol::near(0.05, tol::approx_rel, 0.003));  // stopped by the 5 cm cube
  for (int i = 0; i < 40; ++i) ts = env.step(cmd(0, 0, 1, 0, -1));     // lift 14 cm
  for (int i = 0; i < 40; ++i) ts = env.step(cmd(0, 0, 0, 0, -1));     // hold 2 s
  REQUIRE(ts.type == hympo::StepType::mid);
  INFO("cube bottom at " << env.cube_height() << " m, wrist Fz " << env.wrist_force().z << " N");
  CHECK(env.cube_height() > 0.12);
  CHECK(env.grasp());
  CHECK(env.held());  // both fingers on it, nothing else
  // Holding, the flange carries the cube's weight on top of the tared tool weight.
  CHECK_THAT(env.wrist_force().z, tol::near(env.params().cube_mass * 9.81, tol::approx_rel, 0.1));
  CHECK(env.reward() > 0.9);  // reach ~1, grasp 1, lift ~0.9
  CHECK_THAT(env.lift_reward(), tol::near(robot::tanh_reward(env.cube_height() - 0.15, 0.15)));
  // Opened at the top, the hand lets the cube fall back into the basket: no longer held.
  bool released = false;
  for (int i = 0; i < 40; ++i) {
    ts = env.step(cmd(0, 0, 0, 0, 1));
    released = released || !env.held();
  }
  CHECK(released);
  CHECK_FALSE(env.held());
  CHECK(env.cube_height() < 0.01);
}

TEST_CASE("ArmLift on the Sawyer arm: the scripted grasp-and-lift succeeds and the wrist reads the cube's weight",
          "[arm_lift][arm]") {
  arm_lift::Params p;
  p.arm = true;
  ArmLift env(p);
  hympo::TimeStep ts = env.reset_to({0.02, -0.01, 0.17}, 0.0, 0.08, {0.02, -0.01, 0}, 0.0);
  REQUIRE(ts.observation.size() == ArmLift::arm_observation_dims);
  // The IK put the hand where asked; the joint angles are observed.
  CHECK_THAT(env.hand().x, tol::near(0.02, 0.0, 0.001));
  CHECK_THAT(env.hand().z, tol::near(0.17, 0.0, 0.001));
  for (int i = 0; i < sawyer::dof; ++i)
    CHECK(ts.observation(ArmLift::observation_dims + i) == static_cast<float>(env.arm().arm().q()(i)));
  int k = 0;
  while (env.pinch().z > 0.025 + 0.002 && k++ < 200) ts = env.step(cmd(0, 0, -1, 0, 1));
  REQUIRE(ts.type != hympo::StepType::last);
  CHECK(env.reach_reward() > 0.95);
  for (int i = 0; i < 20; ++i) ts = env.step(cmd(0, 0, 0, 0, -1));
  CHECK(env.grasp());
  for (int i = 0; i < 40; ++i) ts = env.step(cmd(0, 0, 1, 0, -1));
  for (int i = 0; i < 40; ++i) ts = env.step(cmd(0, 0, 0, 0, -1));
  REQUIRE(ts.type == hympo::StepType::mid);
  INFO("cube bottom at " << env.cube_height() << " m, wrist Fz " << env.wrist_force().z << " N");
  CHECK(env.cube_height() > 0.12);
  CHECK(env.grasp());
  CHECK(env.held());
  // The wrist sensor (the fixed joint between the arm's last link and the palm) carries the
  // cube's weight on top of the tared tool.
  CHECK_THAT(env.wrist_force().z, tol::near(env.params().cube_mass * 9.81, tol::approx_rel, 0.1));
  CHECK(env.reward() > 0.9);
}

TEST_CASE("ArmLift: closed fingers pressed onto the cube's top are not a grasp", "[arm_lift]") {
  ArmLift env;
  // Gripper closed, the finger tips 1 cm above the cube's top face (5 cm), over its centre.
  const double tips_above_flange = ArmLift::palm_z / 2 + ArmLift::finger_z;
  env.reset_to({0.0, 0.0, 0.06 + tips_above_flange}, 0.0, 0.0, {0.0, 0.0, 0}, 0.0);
  hympo::TimeStep ts;
  bool touched_down = false;
  for (int i = 0; i < 16; ++i) {  // 17 mm down at 0.3 x 0.07 m/s, closing all the while
    ts = env.step(cmd(0, 0, -0.3, 0, -1));
    REQUIRE(ts.type == hympo::StepType::mid);
    touched_down = touched_down || std::abs(env.wrist_force().z) > 2.0;
    CHECK_FALSE(env.grasp());
    CHECK_FALSE(env.held());  // the fingers may touch it; the floor carries it
  }
  INFO("opening " << env.opening() << " m, wrist Fz " << env.wrist_force().z << " N");
  CHECK(touched_down);  // the fingers did press on the cube
  CHECK(env.opening() < 0.01);
}

TEST_CASE("ArmLift: pushing into the floor exceeds the 15 N force limit and ends the episode", "[arm_lift]") {
  ArmLift env;
  env.reset_to({-0.06, 0.06, 0.12}, 0.0, 0.08, {0.05, -0.05, 0}, 0.0);
  hympo::TimeStep ts;
  int k = 0;
  do ts = env.step(cmd(0, 0, -1, 0, 0));
  while (ts.type == hympo::StepType::mid && ++k < 300);
  INFO("ended after " << k << " steps, hand at z " << env.hand().z);
  CHECK(ts.type == hympo::StepType::last);
  CHECK(ts.discount == 0.0);
  CHECK(k < 100);  // long before the 600-step limit
}

TEST_CASE("ArmLift: episodes are reproducible, observations finite, bad actions rejected", "[arm_lift]") {
  auto run = [](std::uint64_t seed) {
    ArmLift env;
    hympo::Rng rng(seed);
    hympo::TimeStep ts = env.reset(rng);
    REQUIRE(ts.observation.size() == ArmLift::observation_dims);
    hympo::VectorX sum = ts.observation;
    for (int t = 0; t < 60 && ts.type != hympo::StepType::last; ++t) {
      ts = env.step(cmd(std::sin(0.3 * t), std::cos(0.2 * t), -0.3, 0.5, t % 20 < 10 ? 1 : -1));
      REQUIRE(ts.observation.allFinite());
      sum += ts.observation;
    }
    return sum;
  };
  CHECK(run(7) == run(7));
  CHECK(run(7) != run(8));
  ArmLift env;
  hympo::Rng rng(1);
  env.reset(rng);
  CHECK_THROWS_AS(env.step(cmd(std::nan(""), 0, 0, 0, 0)), hympo::EnvironmentError);
}

TEST_CASE("ArmLift: meta actions start from its neutral action, the gripper open", "[arm_lift][meta]") {
  // ActOrRepeat's first "repeat" re-applies the neutral action. Over Discretize<ArmLift, 2, 4>
  // (gripper bins -1 close, +1 open) that must be the open bin, as reset leaves the gripper.
  using Gripper = hympo::Discretize<ArmLift, 2, 4>;
  hympo::ActOrRepeat<Gripper> env{Gripper{ArmLift{}}};
  const auto n = ArmLift{}.neutral_action();
  CHECK(n.continuous(4) == 1.0f);
  CHECK(n.continuous.head(4).isZero());
  CHECK(Gripper{ArmLift{}}.neutral_action().discrete[0] == 1);  // the "open" bin
  hympo::Rng rng(3);
  const hympo::TimeStep ts = env.reset(rng);
  CHECK(env.previous_action().discrete[0] == 1);
  CHECK(env.previous_action().continuous.isZero());
  // The observation's one-hot of the previous gripper bin says "open" too.
  CHECK(ts.observation(ArmLift::observation_dims + 4 + 1) == 1.0);
  hympo::Action<hympo::ActOrRepeat<Gripper>::action_space> repeat;
  repeat.discrete = {0, hympo::ActOrRepeat<Gripper>::repeat};
  env.step(repeat);
  CHECK(env.previous_action().discrete[0] == 1);
}
