// SPDX-License-Identifier: Apache-2.0
// The ODE Sawyer arm against its kinematics and the controller's promises, under gravity at
// the 200 Hz physics rate the tasks use: the bodies sit where forward kinematics puts them and
// the hinges read the configuration; a joint turned by its servo moves the hand as the
// Jacobian says; at zero command the hand holds its pose within 1 mm for 10 s; a 0.05 m/s
// line is tracked within 5% of speed and 2 mm of path; a joint limit is approached by scaling
// the command down; two arms given the same commands stay identical.
#include "arm.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sawyer;

namespace {
constexpr double dt = 0.005;

/// A world with gravity and one arm at the ready posture (or `q`).
struct Rig {
  ode_support::World world;
  OdeArm arm;
  explicit Rig(const Vec7& q = ready_posture()) {
    const dWorldID w = world.create();
    dWorldSetGravity(w, 0, 0, -9.81);
    dWorldSetCFM(w, 1e-6);
    arm.build(w, q);
  }
  void run(const Eigen::Vector3d& v, double wz, double seconds) {
    for (int k = 0; k < static_cast<int>(seconds / dt + 0.5); ++k) {
      arm.control(v, wz, dt);
      world.step(dt);
    }
  }
};
}  // namespace

TEST_CASE("the ODE bodies sit where forward kinematics puts them, and the hinges read the configuration") {
  Vec7 q = ready_posture();
  q(0) += 0.4;
  q(2) -= 0.5;
  q(6) = 3.5;  // beyond pi: read back unwrapped
  Rig rig(q);
  const Frames f = forward(q);
  for (int i = 0; i < dof; ++i) {
    const Eigen::Isometry3d got = rig.arm.link_frame(i);
    CHECK((got.translation() - f.joint[static_cast<std::size_t>(i)].translation()).norm() < 1e-9);
    CHECK((got.linear() - f.joint[static_cast<std::size_t>(i)].linear()).norm() < 1e-9);
  }
  // One physics step at rest (servos at zero velocity): the hinge angles are the configuration.
  rig.world.step(dt);
  rig.arm.control(Eigen::Vector3d::Zero(), 0.0, dt);
  CHECK((rig.arm.q() - q).norm() < 1e-3);
  CHECK((rig.arm.hand_pose().translation() - forward(rig.arm.q()).hand.translation()).norm() <
        1e-5);  // ODE's joint error
}

TEST_CASE("a joint's servo moves the hand as the Jacobian says") {
  for (int i = 0; i < dof; ++i) {
    Rig rig;
    dWorldSetGravity(rig.world.id(), 0, 0, 0);  // no load: the servo reaches its velocity at once
    const Vec7 q0 = rig.arm.q();
    // Joint i alone at 0.2 rad/s for 0.1 s (the controller is bypassed).
    for (int k = 0; k < 20; ++k) {
      for (int m = 0; m < dof; ++m) dJointSetHingeParam(rig.arm.hinge(m), dParamVel, m == i ? 0.2 : 0.0);
      rig.world.step(dt);
    }
    rig.arm.control(Eigen::Vector3d::Zero(), 0.0, 0.0);  // reads the joints (then overwritten)
    const Vec7 q1 = rig.arm.q();
    CHECK(q1(i) - q0(i) == Approx(0.02).epsilon(0.02));
    CHECK((rig.arm.hand_pose().translation() - forward(q1).hand.translation()).norm() < 1e-5);
  }
}

TEST_CASE("at zero command under gravity the hand holds its pose within 1 mm for 10 s") {
  Rig rig;
  const Eigen::Vector3d p0 = rig.arm.hand_pose().translation();
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    rig.run(Eigen::Vector3d::Zero(), 0.0, dt);
    worst = std::max(worst, (rig.arm.hand_pose().translation() - p0).norm());
  }
  CHECK(worst < 0.001);
}

TEST_CASE("the ODE arm tracks a commanded 0.05 m/s line within 5% of speed and 2 mm of path") {
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, -1)}) {
    Rig rig;
    const Eigen::Vector3d p0 = rig.arm.hand_pose().translation();
    double worst_path = 0;
    for (int k = 0; k < 200; ++k) {  // 1 s
      rig.run(0.05 * dir, 0.0, dt);
      const Eigen::Vector3d d = rig.arm.hand_pose().translation() - p0;
      worst_path = std::max(worst_path, (d - d.dot(dir) * dir).norm());
    }
    const double moved = (rig.arm.hand_pose().translation() - p0).dot(dir);
    CHECK(moved == Approx(0.05).epsilon(0.05));
    CHECK(worst_path < 0.002);
    CHECK(rig.arm.hand_velocity().dot(dir) == Approx(0.05).epsilon(0.05));
  }
}

TEST_CASE("a joint limit on the ODE arm is approached with the command scaled down, not passed") {
  Rig rig;
  double max_q6 = -10, min_scale = 1;
  for (int k = 0; k < 1200; ++k) {  // 6 s of a -1 rad/s yaw: joint 6 runs to its upper limit
    rig.run(Eigen::Vector3d::Zero(), -1.0, dt);
    max_q6 = std::max(max_q6, rig.arm.q()(6));
    min_scale = std::min(min_scale, rig.arm.last_control().scale);
  }
  CHECK(max_q6 <= joints[6].upper + 0.01);
  CHECK(rig.arm.q()(6) > joints[6].upper - 0.1);
  CHECK(min_scale < 0.2);
}

TEST_CASE("two ODE arms given the same commands stay identical") {
  Rig a, b;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d v(0.03 * std::sin(k * 0.02), 0.02, -0.01);
    a.run(v, 0.3, dt);
    b.run(v, 0.3, dt);
  }
  CHECK(a.arm.q() == b.arm.q());
}

TEST_CASE("solve_ik reaches a reachable pose and refuses one out of reach, naming it") {
  const Eigen::Vector3d near = forward(ready_posture()).hand.translation() + Eigen::Vector3d(0.05, -0.04, -0.03);
  const Vec7 q = solve_ik(near, 0.2);
  CHECK((forward(q).hand.translation() - near).norm() < 1e-6);
  // 3 m from the base: the arm is about 1 m long. The iterations ended there without a word
  // before, and an episode would have started from that posture.
  CHECK_THROWS_WITH(solve_ik(Eigen::Vector3d(3.0, 0.0, 0.5), 0.0), Catch::Contains("is out of reach"));
}
