// SPDX-License-Identifier: Apache-2.0
// Cartpole on Box2D with dm_control's definitions (dm_control/suite/cartpole.xml and
// cartpole.py, read 2026-12): cart 1 kg on a slider limited to +-1.8 m with damping 5e-4,
// pole a 1 m capsule of 0.1 kg (radius 0.045) on a hinge with damping 2e-6, motor force
// 10 u with u in [-1, 1], gravity 9.81, control step 0.01 s, 1000 steps (time limit 10 s, no
// termination). Observation [cart position, cos angle, sin angle, cart velocity, angular
// velocity] (angle 0 = upright). Reward: upright * centered * small_control * small_velocity
// with upright = (cos + 1) / 2, centered = (1 + tol(x, margin 2)) / 2, small_control =
// (4 + tol(u, margin 1, value 0, quadratic)) / 5, small_velocity = (1 + tol(w, margin 5)) / 2.
// Swing-up starts at x ~ 0.01 N(0,1), angle ~ pi + 0.01 N(0,1); balance at x ~ U(-0.1, 0.1),
// angle ~ U(-0.034, 0.034); velocities ~ 0.01 N(0,1).
// Differences from dm_control (MuJoCo, RK4): Box2D's semi-implicit Euler in 10 substeps of
// 1 ms (it loses energy linearly in the step: 2.4% of a large swing's energy over 5 s at 1 ms,
// 11% at 5 ms), the slider limit as a hard joint limit, and the pole's inertia that of a 1 m x 0.09 m
// box (a capsule's hemispherical ends are left out).
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "box2d_world.hpp"

namespace control {

class Cartpole {
 public:
  using action_space = hympo::Continuous<1>;
  enum class Task { swingup, balance };

  explicit Cartpole(Task task = Task::swingup) : task_(task) {}
  Cartpole(const Cartpole& o) : task_(o.task_) {}  // a copy starts unbuilt: reset() builds its world
  Cartpole& operator=(const Cartpole& o) {
    task_ = o.task_;
    world_.reset();
    return *this;
  }

  static constexpr double dt = 0.01;
  static constexpr int substeps = 10;
  static constexpr int episode_steps = 1000;
  static constexpr double force_gear = 10.0, slider_limit = 1.8, slider_damping = 5e-4, hinge_damping = 2e-6;
  static constexpr double cart_mass = 1.0, pole_mass = 0.1, pole_length = 1.0, pole_radius = 0.045;

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = task_ == Task::swingup ? "cartpole-swingup" : "cartpole-balance";
    s.observation_dims = 5;
    s.action_low = hympo::VectorX::Constant(1, -1);
    s.action_high = hympo::VectorX::Constant(1, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    double x, angle;
    if (task_ == Task::swingup) {
      x = 0.01 * rng.normal();
      angle = std::numbers::pi + 0.01 * rng.normal();
    } else {
      x = rng.uniform(-0.1, 0.1);
      angle = rng.uniform(-0.034, 0.034);
    }
    const double v = 0.01 * rng.normal(), w = 0.01 * rng.normal();
    build(x, angle, v, w);
    t_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const double u = std::fmin(std::fmax(static_cast<double>(a.continuous(0)), -1.0), 1.0);
    for (int i = 0; i < substeps; ++i) {
      const double v = cart_->GetLinearVelocity().x;
      cart_->ApplyForceToCenter(b2Vec2(static_cast<float>(force_gear * u - slider_damping * v), 0.0f), true);
      const float tau =
          static_cast<float>(-hinge_damping * (pole_->GetAngularVelocity() - cart_->GetAngularVelocity()));
      pole_->ApplyTorque(tau, true);
      world_->Step(static_cast<float>(dt / substeps), 8, 3);
    }
    ++t_;
    const double r = reward(u);
    return {t_ >= episode_steps ? hympo::StepType::last : hympo::StepType::mid, r, 1.0, observation()};
  }

  /// dm_control's smooth reward for control u at the current state.
  double reward(double u) const {
    const double c = std::cos(angle()), x = cart_position(), w = angular_velocity();
    const double upright = (c + 1.0) / 2.0;
    const double centered = (1.0 + tolerance(x, 0, 0, 2.0)) / 2.0;
    const double small_control = (4.0 + tolerance(u, 0, 0, 1.0, 0.0, Sigmoid::quadratic)) / 5.0;
    const double small_velocity = (1.0 + tolerance(w, 0, 0, 5.0)) / 2.0;
    return upright * small_control * small_velocity * centered;
  }

  /// Sets the state directly (x, pole angle from upright, cart velocity, angular velocity),
  /// for tests and demonstrations; the episode clock restarts.
  hympo::TimeStep reset_to(double x, double angle, double v, double w) {
    build(x, angle, v, w);
    t_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  double cart_position() const { return cart_->GetPosition().x; }
  double cart_velocity() const { return cart_->GetLinearVelocity().x; }
  /// Pole angle from upright, counter-clockwise positive.
  double angle() const { return pole_->GetAngle(); }
  double angular_velocity() const { return pole_->GetAngularVelocity(); }
  /// Kinetic plus potential energy (pole's centre of mass height above the hinge).
  double energy() const {
    const b2Vec2 vc = cart_->GetLinearVelocity(), vp = pole_->GetLinearVelocity();
    const double w = pole_->GetAngularVelocity();
    const double h = pole_->GetWorldCenter().y - cart_->GetPosition().y;
    return 0.5 * cart_->GetMass() * (vc.x * vc.x + vc.y * vc.y) + 0.5 * pole_->GetMass() * (vp.x * vp.x + vp.y * vp.y) +
           0.5 * pole_->GetInertia() * w * w + pole_->GetMass() * 9.81 * h;
  }
  b2Body* pole() { return pole_; }

  /// The world (null before the first reset), for recordings (recording.hpp).
  const b2World* world() const { return world_.get(); }

 private:
  void build(double x, double angle, double v, double w) {
    world_ = make_world(b2Vec2(0.0f, -9.81f));
    b2BodyDef gd;
    ground_ = world_->CreateBody(&gd);

    b2BodyDef cd;
    cd.type = b2_dynamicBody;
    cd.position.Set(static_cast<float>(x), 0.0f);
    cart_ = world_->CreateBody(&cd);
    b2PolygonShape cs;
    cs.SetAsBox(0.2f, 0.1f);  // dm_control: box half-sizes 0.2 x 0.1 (x, z)
    b2FixtureDef cf;
    cf.shape = &cs;
    cf.density = static_cast<float>(cart_mass / (0.4 * 0.2));
    cf.filter.groupIndex = -1;  // no contacts (dm_control disables them)
    cart_->CreateFixture(&cf);

    b2PrismaticJointDef pj;
    pj.Initialize(ground_, cart_, b2Vec2(static_cast<float>(x), 0.0f), b2Vec2(1.0f, 0.0f));
    pj.localAnchorA.Set(0.0f, 0.0f);
    pj.referenceAngle = 0.0f;
    pj.enableLimit = true;
    pj.lowerTranslation = static_cast<float>(-slider_limit);
    pj.upperTranslation = static_cast<float>(slider_limit);
    world_->CreateJoint(&pj);

    // The pole's centre is half a length from the hinge along its axis (angle 0 = up).
    const double half = pole_length / 2;
    b2BodyDef pd;
    pd.type = b2_dynamicBody;
    pd.position.Set(static_cast<float>(x - half * std::sin(angle)), static_cast<float>(half * std::cos(angle)));
    pd.angle = static_cast<float>(angle);
    pole_ = world_->CreateBody(&pd);
    b2PolygonShape ps;
    ps.SetAsBox(static_cast<float>(pole_radius), static_cast<float>(half));
    b2FixtureDef pf;
    pf.shape = &ps;
    pf.density = static_cast<float>(pole_mass / (2 * pole_radius * pole_length));
    pf.filter.groupIndex = -1;
    pole_->CreateFixture(&pf);

    b2RevoluteJointDef rj;
    rj.Initialize(cart_, pole_, b2Vec2(static_cast<float>(x), 0.0f));
    world_->CreateJoint(&rj);

    cart_->SetLinearVelocity(b2Vec2(static_cast<float>(v), 0.0f));
    // Angular velocity w about the hinge: the pole's centre moves with the cart plus w x r.
    pole_->SetAngularVelocity(static_cast<float>(w));
    pole_->SetLinearVelocity(
        b2Vec2(static_cast<float>(v - w * half * std::cos(angle)), static_cast<float>(-w * half * std::sin(angle))));
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(5);
    const double a = angle();
    o << static_cast<float>(cart_position()), static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
        static_cast<float>(cart_velocity()), static_cast<float>(angular_velocity());
    return o;
  }

  Task task_;
  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  b2Body* cart_ = nullptr;
  b2Body* pole_ = nullptr;
  int t_ = 0;
};

}  // namespace control
