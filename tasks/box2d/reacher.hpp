// SPDX-License-Identifier: Apache-2.0
// Planar two-link reacher on Box2D with dm_control's definitions (dm_control/suite/reacher.xml
// and reacher.py, read 2026-12): arm 0.12 m and hand 0.10 m capsules of radius 0.01 with a
// fingertip sphere of radius 0.01 at 0.12 m from the wrist, density 1000 (arm 0.0419 kg, hand
// 0.0356 kg, finger 0.0042 kg), no gravity, joint damping 0.01, motors 0.05 u N m with
// u in [-1, 1] on the shoulder (unlimited) and the wrist (+-160 degrees), control step 0.02 s,
// 1000 steps (20 s). Start: shoulder ~ U(-pi, pi), wrist ~ U(-160, 160) degrees; target at
// radius ~ U(0.05, 0.20), angle ~ U(0, 2 pi). Observation [shoulder, wrist, target - finger (x, y),
// shoulder and wrist velocities]. Reward (easy): 1 when the finger centre is within 0.05 + 0.01 m
// of the target centre, else 0.
// Differences from dm_control: Box2D in 4 substeps of 5 ms (explicit joint damping at 20 ms is
// unstable on these 40 g links), masses and inertias set from the capsules' volumes (each link
// a uniform rod of its length, the finger a point mass).
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "box2d_world.hpp"

namespace control {

class Reacher {
 public:
  using action_space = hympo::Continuous<2>;

  static constexpr double dt = 0.02, gear = 0.05, damping = 0.01, wrist_limit = 160.0 * std::numbers::pi / 180.0;
  static constexpr double arm_length = 0.12, hand_length = 0.10, finger_offset = 0.12, radius = 0.01;
  static constexpr double target_size = 0.05;  // easy
  static constexpr int substeps = 4, episode_steps = 1000;

  Reacher() = default;
  Reacher(const Reacher&) {}  // a copy starts unbuilt: reset() builds its world
  Reacher& operator=(const Reacher&) {
    world_.reset();
    return *this;
  }

  static double capsule_mass(double length) {
    return 1000.0 *
           (std::numbers::pi * radius * radius * length + 4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
  }
  static double finger_mass() { return 1000.0 * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "reacher-easy";
    s.observation_dims = 6;
    s.action_low = hympo::VectorX::Constant(2, -1);
    s.action_high = hympo::VectorX::Constant(2, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    const double shoulder = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double wrist = rng.uniform(-wrist_limit, wrist_limit);
    const double angle = rng.uniform(0.0, 2 * std::numbers::pi), r = rng.uniform(0.05, 0.20);
    return reset_to(shoulder, wrist, r * std::sin(angle), r * std::cos(angle));
  }

  /// Joint angles and target position set directly (tests, demonstrations).
  hympo::TimeStep reset_to(double shoulder, double wrist, double target_x, double target_y) {
    target_x_ = target_x;
    target_y_ = target_y;
    build(shoulder, wrist);
    t_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const double u0 = std::fmin(std::fmax(static_cast<double>(a.continuous(0)), -1.0), 1.0);
    const double u1 = std::fmin(std::fmax(static_cast<double>(a.continuous(1)), -1.0), 1.0);
    for (int i = 0; i < substeps; ++i) {
      const double w_shoulder = arm_->GetAngularVelocity();
      const double w_wrist = hand_->GetAngularVelocity() - w_shoulder;
      const double tau_s = gear * u0 - damping * w_shoulder;
      const double tau_w = gear * u1 - damping * w_wrist;
      // A joint torque acts on the child and, reversed, on the parent.
      arm_->ApplyTorque(static_cast<float>(tau_s - tau_w), true);
      hand_->ApplyTorque(static_cast<float>(tau_w), true);
      world_->Step(static_cast<float>(dt / substeps), 8, 3);
    }
    ++t_;
    return {t_ >= episode_steps ? hympo::StepType::last : hympo::StepType::mid, reward(), 1.0, observation()};
  }

  double reward() const { return finger_distance() <= target_size + radius ? 1.0 : 0.0; }
  double finger_distance() const {
    const b2Vec2 f = finger();
    return std::hypot(target_x_ - f.x, target_y_ - f.y);
  }
  b2Vec2 finger() const { return hand_->GetWorldPoint(b2Vec2(static_cast<float>(finger_offset), 0.0f)); }
  double shoulder_angle() const { return arm_->GetAngle(); }
  double wrist_angle() const { return hand_->GetAngle() - arm_->GetAngle(); }
  /// Angular momentum about the shoulder (conserved when no torque acts).
  double angular_momentum() const {
    double l = 0;
    for (const b2Body* b : {static_cast<const b2Body*>(arm_), static_cast<const b2Body*>(hand_)}) {
      const b2Vec2 c = b->GetWorldCenter(), v = b->GetLinearVelocity();
      const double i_cm = b->GetInertia() - b->GetMass() * b->GetLocalCenter().LengthSquared();  // about the centre
      l += i_cm * b->GetAngularVelocity() + b->GetMass() * (c.x * v.y - c.y * v.x);
    }
    return l;
  }
  /// Gives the links angular velocities (shoulder, wrist relative), for tests.
  void set_velocities(double w_shoulder, double w_wrist) {
    arm_->SetAngularVelocity(static_cast<float>(w_shoulder));
    hand_->SetAngularVelocity(static_cast<float>(w_shoulder + w_wrist));
    const b2Vec2 wc = arm_->GetWorldCenter(), hc = hand_->GetWorldCenter();
    const b2Vec2 wrist = arm_->GetWorldPoint(b2Vec2(static_cast<float>(arm_length), 0));
    const auto ws = static_cast<float>(w_shoulder), wh = static_cast<float>(w_shoulder + w_wrist);
    arm_->SetLinearVelocity(b2Vec2(-ws * wc.y, ws * wc.x));
    const b2Vec2 vw(-ws * wrist.y, ws * wrist.x);
    hand_->SetLinearVelocity(b2Vec2(vw.x - wh * (hc.y - wrist.y), vw.y + wh * (hc.x - wrist.x)));
  }

  /// The world (null before the first reset), for recordings (recording.hpp).
  const b2World* world() const { return world_.get(); }

 private:
  void build(double shoulder, double wrist) {
    world_ = make_world(b2Vec2(0.0f, 0.0f));
    b2BodyDef gd;
    ground_ = world_->CreateBody(&gd);
    arm_ = link(b2Vec2(0, 0), shoulder, arm_length, capsule_mass(arm_length), 0.0);
    const b2Vec2 wrist_at(static_cast<float>(arm_length * std::cos(shoulder)),
                          static_cast<float>(arm_length * std::sin(shoulder)));
    hand_ = link(wrist_at, shoulder + wrist, hand_length, capsule_mass(hand_length), finger_mass());
    b2RevoluteJointDef s;
    s.Initialize(ground_, arm_, b2Vec2(0, 0));
    world_->CreateJoint(&s);
    b2RevoluteJointDef w;
    w.Initialize(arm_, hand_, wrist_at);
    w.enableLimit = true;
    w.lowerAngle = static_cast<float>(-wrist_limit);
    w.upperAngle = static_cast<float>(wrist_limit);
    world_->CreateJoint(&w);
  }

  b2Body* link(b2Vec2 origin, double angle, double length, double mass, double tip_mass) {
    return make_rod(*world_, origin, angle, b2Vec2(1, 0), length, radius, mass, tip_mass, finger_offset);
  }

  hympo::VectorX observation() const {
    const b2Vec2 f = finger();
    hympo::VectorX o(6);
    o << static_cast<float>(shoulder_angle()), static_cast<float>(wrist_angle()), static_cast<float>(target_x_ - f.x),
        static_cast<float>(target_y_ - f.y), static_cast<float>(arm_->GetAngularVelocity()),
        static_cast<float>(hand_->GetAngularVelocity() - arm_->GetAngularVelocity());
    return o;
  }

  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  b2Body* arm_ = nullptr;
  b2Body* hand_ = nullptr;
  double target_x_ = 0, target_y_ = 0;
  int t_ = 0;
};

}  // namespace control
