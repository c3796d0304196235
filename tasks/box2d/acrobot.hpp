// SPDX-License-Identifier: Apache-2.0
// Acrobot swing-up on Box2D with dm_control's definitions (dm_control/suite/acrobot.xml and
// acrobot.py, read 2026-12; Coulom's model): two 1 m links of 1 kg hanging from a shoulder,
// joint damping 0.05 on both joints, a motor of 2 u N m (u in [-1, 1]) on the elbow only,
// gravity 9.81, control step 0.01 s, 1000 steps. Start: both joint angles ~ U(-pi, pi), at
// rest. Observation [x and y components of each link's axis (4), shoulder and elbow
// velocities]. Reward: tolerance(tip-to-target distance, bounds (0, 0.2), margin 1) with the
// target 2 m above the shoulder (the arm stretched straight up), Gaussian sigmoid.
// Differences from dm_control (MuJoCo, RK4): Box2D in 10 substeps of 1 ms, each link a uniform
// rod (the capsules' radii of 5 cm are left out of the inertia).
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "box2d_world.hpp"

namespace control {

class Acrobot {
 public:
  using action_space = hympo::Continuous<1>;

  static constexpr double dt = 0.01, gear = 2.0, link_length = 1.0, link_mass = 1.0, target_radius = 0.2;
  static constexpr int substeps = 10, episode_steps = 1000;

  /// damping: dm_control's 0.05 N m s on each joint (0 in the energy test).
  explicit Acrobot(double damping = 0.05) : damping_(damping) {}
  Acrobot(const Acrobot& o) : damping_(o.damping_) {}  // a copy starts unbuilt: reset() builds its world
  Acrobot& operator=(const Acrobot& o) {
    damping_ = o.damping_;
    world_.reset();
    return *this;
  }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "acrobot-swingup";
    s.observation_dims = 6;
    s.action_low = hympo::VectorX::Constant(1, -1);
    s.action_high = hympo::VectorX::Constant(1, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    const double shoulder = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double elbow = rng.uniform(-std::numbers::pi, std::numbers::pi);
    return reset_to(shoulder, elbow);
  }

  /// Joint angles set directly (0, 0: stretched straight up), at rest.
  hympo::TimeStep reset_to(double shoulder, double elbow) {
    world_ = make_world(b2Vec2(0.0f, -9.81f));
    b2BodyDef gd;
    ground_ = world_->CreateBody(&gd);
    upper_ = link(b2Vec2(0, 0), shoulder);
    const b2Vec2 elbow_at = upper_->GetWorldPoint(b2Vec2(0, static_cast<float>(link_length)));
    lower_ = link(elbow_at, shoulder + elbow);
    b2RevoluteJointDef s;
    s.Initialize(ground_, upper_, b2Vec2(0, 0));
    world_->CreateJoint(&s);
    b2RevoluteJointDef e;
    e.Initialize(upper_, lower_, elbow_at);
    world_->CreateJoint(&e);
    t_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const double u = std::fmin(std::fmax(static_cast<double>(a.continuous(0)), -1.0), 1.0);
    for (int i = 0; i < substeps; ++i) {
      const double w1 = upper_->GetAngularVelocity(), w2 = lower_->GetAngularVelocity() - w1;
      const double tau_s = -damping_ * w1, tau_e = gear * u - damping_ * w2;
      upper_->ApplyTorque(static_cast<float>(tau_s - tau_e), true);  // the elbow torque reacts on the upper link
      lower_->ApplyTorque(static_cast<float>(tau_e), true);
      world_->Step(static_cast<float>(dt / substeps), 8, 3);
    }
    ++t_;
    return {t_ >= episode_steps ? hympo::StepType::last : hympo::StepType::mid, reward(), 1.0, observation()};
  }

  double reward() const { return tolerance(tip_to_target(), 0.0, target_radius, 1.0); }
  b2Vec2 tip() const { return lower_->GetWorldPoint(b2Vec2(0, static_cast<float>(link_length))); }
  double tip_to_target() const {
    const b2Vec2 p = tip();
    return std::hypot(p.x, p.y - 2 * link_length);
  }
  /// Kinetic plus potential energy (zero height at the shoulder).
  double energy() const {
    double e = 0;
    for (const b2Body* b : {static_cast<const b2Body*>(upper_), static_cast<const b2Body*>(lower_)}) {
      const b2Vec2 v = b->GetLinearVelocity();
      const double i_cm = b->GetInertia() - b->GetMass() * b->GetLocalCenter().LengthSquared();
      const double w = b->GetAngularVelocity();
      e += 0.5 * b->GetMass() * (v.x * v.x + v.y * v.y) + 0.5 * i_cm * w * w +
           b->GetMass() * 9.81 * b->GetWorldCenter().y;
    }
    return e;
  }

  /// The world (null before the first reset), for recordings (recording.hpp).
  const b2World* world() const { return world_.get(); }

 private:
  // A link from `origin` along the body's +y axis, rotated by `angle` (0: up).
  b2Body* link(b2Vec2 origin, double angle) {
    return make_rod(*world_, origin, angle, b2Vec2(0, 1), link_length, 0.05, link_mass);
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(6);
    const b2Vec2 a1 = upper_->GetWorldVector(b2Vec2(0, 1)), a2 = lower_->GetWorldVector(b2Vec2(0, 1));
    const double w1 = upper_->GetAngularVelocity();
    o << a1.x, a2.x, a1.y, a2.y, static_cast<float>(w1), static_cast<float>(lower_->GetAngularVelocity() - w1);
    return o;
  }

  double damping_;
  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  b2Body* upper_ = nullptr;
  b2Body* lower_ = nullptr;
  int t_ = 0;
};

}  // namespace control
