// SPDX-License-Identifier: Apache-2.0
// The Sawyer arm as an ODE articulated body (issue 19's model; its tables and controller are in
// sawyer.hpp):
//  - seven bodies, one per link, each at its link's centre of mass with the published mass and
//    inertia (ODE puts a body's frame at its centre of mass, so a link's frame is the body's
//    pose less the centre-of-mass offset);
//  - seven hinges at the published joint frames, each with its motor as the joint's velocity
//    servo at the joint's torque limit (80, 80, 40, 40, 9, 9, 9 N m), the published joint
//    damping (5 N m s) as a torque, and ODE's stops at the joint limits where they lie inside
//    (-pi, pi) (ODE ignores hinge stops outside it; the controller's limit scaling holds the
//    others);
//  - the base fixed to the world (joint 0 hinges on the static environment);
//  - the Cartesian velocity controller (sawyer::CartesianVelocity) at the physics rate: the
//    commanded hand velocity is integrated into a target, and the controller is given the
//    command plus a proportional pull to that target, so that gravity and joint friction do
//    not make the hand drift (the robot's controller closes the same loop).
// Joint angles are read from the hinges and unwrapped across +-pi (joints 1 and 6 range
// beyond it). The tasks hold the arm through sawyer::ArmHand (arm_hand.hpp, arm_hand.cpp).
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "gripper.hpp"
#include "ode_world.hpp"
#include "sawyer.hpp"

namespace sawyer {

struct ArmParams {
  double position_gain = 10.0;  ///< 1/s: the pull of the hand towards its integrated target
  ControllerConfig controller{};
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< the arm base's position in the world
};

class OdeArm {
 public:
  explicit OdeArm(ArmParams p = {}) : p_(p), ctrl_(p.controller) {}

  /// Creates the bodies and joints in `w` at configuration `q` (the hinges' zero is q = 0).
  void build(dWorldID w, const Vec7& q) {
    const Frames zero = in_world(forward(Vec7::Zero()));
    for (int i = 0; i < dof; ++i) {
      const auto& l = links[static_cast<std::size_t>(i)];
      dBodyID b = dBodyCreate(w);
      dMass m;
      dMassSetParameters(&m, l.mass, 0, 0, 0, l.inertia[0], l.inertia[3], l.inertia[5], l.inertia[1], l.inertia[2],
                         l.inertia[4]);
      dBodySetMass(b, &m);
      bodies_[static_cast<std::size_t>(i)] = b;
      place(i, zero.joint[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < dof; ++i) {
      const auto& t = zero.joint[static_cast<std::size_t>(i)];
      dJointID j = dJointCreateHinge(w, nullptr);
      // The child first: ODE's hinge angle (and its motor's velocity) is the first body's
      // rotation about the axis relative to the second, which is q_i so; joint 0's second
      // body is the static environment.
      dJointAttach(j, bodies_[static_cast<std::size_t>(i)],
                   i == 0 ? nullptr : bodies_[static_cast<std::size_t>(i - 1)]);
      dJointSetHingeAnchor(j, t.translation().x(), t.translation().y(), t.translation().z());
      const Eigen::Vector3d z = t.linear().col(2);
      dJointSetHingeAxis(j, z.x(), z.y(), z.z());
      const auto& jd = joints[static_cast<std::size_t>(i)];
      if (jd.lower > -std::numbers::pi) dJointSetHingeParam(j, dParamLoStop, jd.lower);
      if (jd.upper < std::numbers::pi) dJointSetHingeParam(j, dParamHiStop, jd.upper);
      dJointSetHingeParam(j, dParamFMax, jd.effort);
      dJointSetHingeParam(j, dParamVel, 0.0);
      hinges_[static_cast<std::size_t>(i)] = j;
    }
    set_configuration(q);
  }

  /// Moves every body to configuration q at rest, and the hand's target to its pose there.
  void set_configuration(const Vec7& q) {
    const Frames f = in_world(forward(q));
    for (int i = 0; i < dof; ++i) {
      place(i, f.joint[static_cast<std::size_t>(i)]);
      dBodySetLinearVel(bodies_[static_cast<std::size_t>(i)], 0, 0, 0);
      dBodySetAngularVel(bodies_[static_cast<std::size_t>(i)], 0, 0, 0);
    }
    q_ = q;
    target_ = f.hand.translation();
  }

  /// The joint angles read from the hinges (unwrapped), and their rates.
  const Vec7& q() const { return q_; }
  Vec7 qdot() const {
    Vec7 v;
    for (int i = 0; i < dof; ++i) v(i) = dJointGetHingeAngleRate(hinges_[static_cast<std::size_t>(i)]);
    return v;
  }
  /// Link i's frame as ODE has it (the body's pose less its centre-of-mass offset).
  Eigen::Isometry3d link_frame(int i) const {
    const dBodyID b = bodies_[static_cast<std::size_t>(i)];
    const dReal* p = dBodyGetPosition(b);
    const dReal* r = dBodyGetRotation(b);  // 3 x 4, row-major
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) t.linear()(row, col) = r[row * 4 + col];
    const auto& c = links[static_cast<std::size_t>(i)].com;
    t.translation() = Eigen::Vector3d(p[0], p[1], p[2]) - t.linear() * Eigen::Vector3d(c[0], c[1], c[2]);
    return t;
  }
  /// The hand frame from the last body (what a sensor on the robot would report).
  Eigen::Isometry3d hand_pose() const { return link_frame(dof - 1) * origin(hand); }
  /// The hand's linear velocity from the last body's motion.
  Eigen::Vector3d hand_velocity() const {
    const Eigen::Vector3d p = hand_pose().translation();
    dVector3 v;
    dBodyGetPointVel(bodies_[dof - 1], p.x(), p.y(), p.z(), v);
    return {v[0], v[1], v[2]};
  }
  const Eigen::Vector3d& target() const { return target_; }
  const Eigen::Vector3d& base() const { return p_.base; }
  dBodyID body(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  dJointID hinge(int i) const { return hinges_[static_cast<std::size_t>(i)]; }
  const ControlOutput& last_control() const { return last_; }

  /// Before one physics step of length dt: reads the joints, advances the target by v dt, and
  /// sets every joint's servo velocity and damping torque.
  void control(const Eigen::Vector3d& v, double wz, double dt) {
    read_joints();
    target_ += v * dt;
    const Eigen::Vector3d p = p_.base + forward(q_).hand.translation();
    last_ = ctrl_(q_, v + p_.position_gain * (target_ - p), wz);
    const Vec7 rate = qdot();
    for (int i = 0; i < dof; ++i) {
      const dJointID j = hinges_[static_cast<std::size_t>(i)];
      dJointSetHingeParam(j, dParamVel, last_.qdot(i));
      dJointAddHingeTorque(j, -joint_damping * rate(i));
    }
  }

 private:
  Frames in_world(Frames f) const {
    for (auto& t : f.joint) t.pretranslate(p_.base);
    f.hand.pretranslate(p_.base);
    return f;
  }
  void place(int i, const Eigen::Isometry3d& frame) {
    const auto& c = links[static_cast<std::size_t>(i)].com;
    const Eigen::Vector3d p = frame * Eigen::Vector3d(c[0], c[1], c[2]);
    dMatrix3 r;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) r[row * 4 + col] = frame.linear()(row, col);
      r[row * 4 + 3] = 0;
    }
    const dBodyID b = bodies_[static_cast<std::size_t>(i)];
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dBodySetRotation(b, r);
  }
  void read_joints() {
    for (int i = 0; i < dof; ++i) {
      const double a = dJointGetHingeAngle(hinges_[static_cast<std::size_t>(i)]);  // in [-pi, pi]
      q_(i) += ode_support::wrap(a - q_(i));
    }
  }

  ArmParams p_;
  CartesianVelocity ctrl_;
  std::array<dBodyID, 7> bodies_{};
  std::array<dJointID, 7> hinges_{};
  Vec7 q_ = Vec7::Zero();
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  ControlOutput last_{};
};

/// The joint angles that put the hand at `p` (the arm base's frame), pointing down with the
/// ready posture's heading turned by `yaw`: damped-least-squares iterations from the ready
/// posture, kinematics only. Throws std::runtime_error naming the pose when the iterations
/// end more than 0.1 mm or 1 mrad away (out of reach): an episode never starts from a wrong
/// posture.
inline Vec7 solve_ik(const Eigen::Vector3d& p, double yaw, int iterations = 200) {
  // Exactly down (the ready posture itself is tilted by 0.03 rad, which the controller's
  // orientation feedback would then take out, moving a tool's tip sideways).
  const Eigen::Vector3d x0 = forward(ready_posture()).hand.linear().col(0);
  const Eigen::Vector3d zd = -Eigen::Vector3d::UnitZ(), xd = Eigen::Vector3d(x0.x(), x0.y(), 0.0).normalized();
  Eigen::Matrix3d down;
  down << xd, zd.cross(xd), zd;
  const Eigen::Matrix3d want = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * down;
  auto error = [&](const Frames& f) {
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - f.hand.translation();
    Eigen::Vector3d eo = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) eo += 0.5 * f.hand.linear().col(c).cross(want.col(c));
    e.tail<3>() = eo;
    return e;
  };
  Vec7 q = ready_posture();
  for (int k = 0; k < iterations; ++k) {
    const Frames f = forward(q);
    const Eigen::Matrix<double, 6, 1> e = error(f);
    if (e.norm() < 1e-10) break;
    const Jacobian j = jacobian(f);
    const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
    q += j.transpose() * jjt.ldlt().solve(e);
  }
  const Eigen::Matrix<double, 6, 1> e = error(forward(q));
  if (!q.allFinite() || !(e.head<3>().norm() <= 1e-4) || !(e.tail<3>().norm() <= 1e-3)) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "sawyer::solve_ik: the hand pose (%.4g, %.4g, %.4g) m from the arm's base, yaw %.4g rad, is out of "
                  "reach: %.3g m and %.3g rad away after %d iterations",
                  p.x(), p.y(), p.z(), yaw, e.head<3>().norm(), e.tail<3>().norm(), iterations);
    throw std::runtime_error(msg);
  }
  return q;
}

}  // namespace sawyer
