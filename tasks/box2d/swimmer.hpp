// SPDX-License-Identifier: Apache-2.0
// Planar N-link swimmer in a viscous-free dense fluid on Box2D, with dm_control's definitions
// (dm_control/suite/swimmer.xml and swimmer.py, read 2026-12; "swimmer6" is N = 6):
//  - N segments of 0.1 m in a chain, each a 0.01 kg box of full size 0.002 x 0.1 x 0.02 m
//    (the "inertial" geom; the visual capsules have mass 0), head first, no gravity in the
//    plane, no contacts;
//  - N - 1 hinges limited to +-360/N degrees, motors of gear 5e-4 N m with u in [-1, 1];
//  - fluid of density 3000 with MuJoCo's inertia-box model (mujoco doc/computation/fluid.rst):
//    in each segment's frame, with the box's half sizes r, f_i = -2 rho r_j r_k |v_i| v_i and
//    g_z = -rho/2 r_z (r_x^4 + r_y^4) |w| w: a segment is pushed 50 times harder across its
//    length than along it, which is what makes undulation swim;
//  - physics step 2 ms, control step 30 ms, 1000 steps (30 s);
//  - start: head heading ~ U(-pi, pi), each joint ~ U(-limit, limit); target (a sphere of
//    radius 0.1) uniform in a square of half side 2 m, or 0.3 m with probability 0.2;
//  - observation: joint angles (N - 1), the nose-to-target vector in the head frame (2), each
//    segment's local velocity (vx, vy, w_z) at its centre (3 N);
//  - reward: tolerance(|nose - target|, bounds (0, 0.1), margin 0.5, long_tail).
// Differences from dm_control: Box2D's semi-implicit Euler and hard joint limits (MuJoCo's
// limits are soft, solreflimit 0.05), no joint armature (MuJoCo adds 1e-6 kg m^2 per hinge to a
// segment inertia of 8.3e-6), the fluid force evaluated at each segment's centre once per 2 ms
// physics step (as MuJoCo does).
#pragma once

#include <hympo/hympo.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "box2d_world.hpp"

namespace control {

template <int N>
class Swimmer {
  static_assert(N >= 3, "dm_control's swimmer has at least 3 segments");

 public:
  static constexpr int links = N, joints = N - 1;
  using action_space = hympo::Continuous<joints>;

  static constexpr double segment_length = 0.1, segment_mass = 0.01;
  static constexpr double half_x = 0.001, half_y = 0.05, half_z = 0.01;  // the inertial box
  static constexpr double gear = 5e-4, density = 3000.0;
  static constexpr double joint_limit = 2 * std::numbers::pi / N;  // 360/N degrees
  static constexpr double nose_offset = 0.06;                      // ahead of the head's centre
  static constexpr double target_size = 0.1;
  static constexpr double physics_dt = 0.002, dt = 0.03;
  static constexpr int substeps = 15, episode_steps = 1000;
  static constexpr int observation_dims = joints + 2 + 3 * N;

  /// `fluid_density` = 0 switches the fluid off (tests: internal torques alone cannot move
  /// the centre of mass).
  explicit Swimmer(double fluid_density = density) : rho_(fluid_density) {}
  Swimmer(const Swimmer& o) : rho_(o.rho_) {}  // a copy starts unbuilt: reset() builds its world
  Swimmer& operator=(const Swimmer& o) {
    rho_ = o.rho_;
    world_.reset();
    return *this;
  }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "swimmer" + std::to_string(N);
    s.observation_dims = observation_dims;
    s.action_low = hympo::VectorX::Constant(joints, -1);
    s.action_high = hympo::VectorX::Constant(joints, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    std::array<double, joints> q{};
    for (auto& x : q) x = rng.uniform(-joint_limit, joint_limit);
    const double box = rng.uniform() < 0.2 ? 0.3 : 2.0;
    const double tx = rng.uniform(-box, box), ty = rng.uniform(-box, box);
    return reset_to(heading, q, tx, ty);
  }

  /// Heading (the head's angle; 0 = the chain trails along +y), joint angles and target set
  /// directly (tests, demonstrations). The head's front end starts at (0, -0.05).
  hympo::TimeStep reset_to(double heading, const std::array<double, joints>& q, double target_x, double target_y) {
    for (double x : q)
      if (!(std::abs(x) <= joint_limit))
        throw hympo::EnvironmentError("Swimmer::reset_to: a joint angle is outside +-360/N degrees");
    target_x_ = target_x;
    target_y_ = target_y;
    world_ = make_world(b2Vec2(0.0f, 0.0f));
    double angle = heading;
    b2Vec2 front(0.0f, -static_cast<float>(segment_length / 2));
    for (int i = 0; i < N; ++i) {
      if (i > 0) angle += q[static_cast<std::size_t>(i - 1)];
      // make_rod puts the body origin at the front end and the rod along local +y.
      body_[static_cast<std::size_t>(i)] =
          make_rod(*world_, front, angle, b2Vec2(0, 1), segment_length, half_x, segment_mass);
      front = body_[static_cast<std::size_t>(i)]->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(segment_length)));
    }
    for (int i = 0; i < joints; ++i) {
      b2RevoluteJointDef j;
      j.bodyA = body_[static_cast<std::size_t>(i)];
      j.bodyB = body_[static_cast<std::size_t>(i + 1)];
      j.localAnchorA.Set(0.0f, static_cast<float>(segment_length));
      j.localAnchorB.Set(0.0f, 0.0f);
      j.referenceAngle = 0.0f;  // joint angle 0 = straight chain
      j.enableLimit = true;
      j.lowerAngle = static_cast<float>(-joint_limit);
      j.upperAngle = static_cast<float>(joint_limit);
      joint_[static_cast<std::size_t>(i)] = static_cast<b2RevoluteJoint*>(world_->CreateJoint(&j));
    }
    t_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    std::array<double, joints> tau{};
    for (int i = 0; i < joints; ++i) {
      const double u = static_cast<double>(a.continuous(i));
      if (!std::isfinite(u)) throw hympo::EnvironmentError("Swimmer::step: a motor command is NaN or inf");
      tau[static_cast<std::size_t>(i)] = gear * std::fmin(std::fmax(u, -1.0), 1.0);
    }
    for (int s = 0; s < substeps; ++s) {
      for (int i = 0; i < joints; ++i) {  // +tau on the child, -tau on the parent
        body_[static_cast<std::size_t>(i)]->ApplyTorque(static_cast<float>(-tau[static_cast<std::size_t>(i)]), true);
        body_[static_cast<std::size_t>(i + 1)]->ApplyTorque(static_cast<float>(tau[static_cast<std::size_t>(i)]), true);
      }
      if (rho_ > 0)
        for (b2Body* b : body_) apply_fluid(b);
      world_->Step(static_cast<float>(physics_dt), 8, 3);
    }
    ++t_;
    return {t_ >= episode_steps ? hympo::StepType::last : hympo::StepType::mid, reward(), 1.0, observation()};
  }

  double reward() const {
    return tolerance(nose_distance(), 0.0, target_size, 5 * target_size, 0.1, Sigmoid::long_tail);
  }
  b2Vec2 nose() const {
    return body_[0]->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(segment_length / 2 - nose_offset)));
  }
  double nose_distance() const {
    const b2Vec2 n = nose();
    return std::hypot(target_x_ - n.x, target_y_ - n.y);
  }
  double joint_angle(int i) const { return joint_[static_cast<std::size_t>(i)]->GetJointAngle(); }
  b2Vec2 centre_of_mass() const {
    b2Vec2 c(0, 0);
    for (const b2Body* b : body_) c += b->GetWorldCenter();
    return b2Vec2(c.x / N, c.y / N);  // equal masses
  }
  b2Vec2 linear_momentum() const {
    b2Vec2 p(0, 0);
    for (const b2Body* b : body_) p += b->GetMass() * b->GetLinearVelocity();
    return p;
  }
  double kinetic_energy() const {
    double e = 0;
    for (const b2Body* b : body_) {
      const double i_cm = b->GetInertia() - b->GetMass() * b->GetLocalCenter().LengthSquared();
      e += 0.5 * b->GetMass() * b->GetLinearVelocity().LengthSquared() +
           0.5 * i_cm * b->GetAngularVelocity() * b->GetAngularVelocity();
    }
    return e;
  }
  /// Sets every segment moving with the same velocity (tests).
  void push(b2Vec2 v) {
    for (b2Body* b : body_) b->SetLinearVelocity(v);
  }

  /// The world (null before the first reset), for recordings (recording.hpp).
  const b2World* world() const { return world_.get(); }

 private:
  void apply_fluid(b2Body* b) const {
    const b2Vec2 c = b->GetWorldCenter();
    const b2Vec2 v = b->GetLocalVector(b->GetLinearVelocityFromWorldPoint(c));
    const double vx = v.x, vy = v.y, w = b->GetAngularVelocity();
    const double fx = -2 * rho_ * half_y * half_z * std::abs(vx) * vx;
    const double fy = -2 * rho_ * half_x * half_z * std::abs(vy) * vy;
    const double g = -0.5 * rho_ * half_z * (std::pow(half_x, 4) + std::pow(half_y, 4)) * std::abs(w) * w;
    b->ApplyForce(b->GetWorldVector(b2Vec2(static_cast<float>(fx), static_cast<float>(fy))), c, true);
    b->ApplyTorque(static_cast<float>(g), true);
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(observation_dims);
    int k = 0;
    for (int i = 0; i < joints; ++i) o(k++) = static_cast<float>(joint_angle(i));
    const b2Vec2 n = nose();
    const b2Vec2 to =
        body_[0]->GetLocalVector(b2Vec2(static_cast<float>(target_x_) - n.x, static_cast<float>(target_y_) - n.y));
    o(k++) = to.x;
    o(k++) = to.y;
    for (const b2Body* b : body_) {
      const b2Vec2 c = b->GetWorldCenter();
      const b2Vec2 v = b->GetLocalVector(b->GetLinearVelocityFromWorldPoint(c));
      o(k++) = v.x;
      o(k++) = v.y;
      o(k++) = b->GetAngularVelocity();
    }
    return o;
  }

  double rho_;
  std::unique_ptr<b2World> world_;
  std::array<b2Body*, N> body_{};
  std::array<b2RevoluteJoint*, joints> joint_{};
  double target_x_ = 0, target_y_ = 0;
  int t_ = 0;
};

using Swimmer6 = Swimmer<6>;

}  // namespace control
