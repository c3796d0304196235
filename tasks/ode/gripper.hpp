// SPDX-License-Identifier: Apache-2.0
// A Sawyer-like Cartesian-velocity end effector in ODE for the arm-lift and peg-in-hole tasks,
// wired as ../shared/notes/physics-engines.md sections 4 and appendix B measured it:
//  - a 0.2 kg flange body (no geometry) driven either by an LMotor on 3 global axes (the
//    commanded Cartesian velocity, FMax 100 N: stiff) or, as both tasks use it, by an
//    impedance controller whose set-point integrates the commanded velocity (Flange::stiffness;
//    a compliant arm like the Sawyer, whose series-elastic joints give under contact), and a
//    user-mode AMotor that holds it upright and turns it about the vertical at the commanded
//    yaw rate (FMax 10 N m): the robot's Cartesian velocity controller with finite force, not
//    a kinematic body;
//  - a tool (the palm with two fingers, or a peg) fixed to the flange with joint feedback: the
//    wrist force/torque sensor, tared at reset;
//  - velocity set-points ramped over the physics steps of a control period (an unramped
//    0.07 m/s stop gave 16-34 N wrist spikes, ramped at most 1.7 N);
//  - contacts: soft (kp 1e6 N/m, kd 1e3 N s/m as ERP/CFM for the physics step), mu 1,
//    Approx1; static-static pairs, jointed pairs and finger-finger pairs are skipped.
// The robot's reach is a box: a command that would leave it is cut on that axis.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "ode_world.hpp"
#include "robot_support.hpp"

namespace robot {

/// The scene's ODE objects: world, collision space, contact group, and the near callback's
/// bookkeeping (which tool bodies touched which object in the last physics step).
class Scene {
 public:
  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene() { destroy(); }

  dWorldID create(double gravity = 9.81) {
    destroy();
    const dWorldID w = world_.create();
    dWorldSetGravity(w, 0, 0, -gravity);
    dWorldSetCFM(w, 1e-6);  // a harmless margin against redundant rows (notes 2.4); set before joints
    dWorldSetContactSurfaceLayer(w, 0.0005);
    dWorldSetContactMaxCorrectingVel(w, 0.5);
    space_ = dHashSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(space_, 0, 0, 1, 0);
    ignored_.clear();
    watched_ = nullptr;
    touchers_.clear();
    touched_.clear();
    touched_other_ = false;
    return w;
  }
  void destroy() {
    if (contacts_) dJointGroupDestroy(contacts_);
    if (space_) dSpaceDestroy(space_);  // destroys its geoms
    contacts_ = nullptr;
    space_ = nullptr;
    world_.destroy();
  }
  /// After an ODE error: the world is abandoned, collision objects freed.
  void poison() {
    if (contacts_) dJointGroupDestroy(contacts_);
    if (space_) dSpaceDestroy(space_);
    contacts_ = nullptr;
    space_ = nullptr;
    world_.poison();
  }
  explicit operator bool() const { return static_cast<bool>(world_); }
  dWorldID world() const { return world_.id(); }
  dSpaceID space() const { return space_; }
  dGeomID ground() const { return ground_; }

  /// Pairs that never collide (e.g. the two fingers: redundant constraints, LCP errors).
  void ignore_pair(dBodyID a, dBodyID b) { ignored_.push_back({a, b}); }
  /// Bodies whose contacts with `watched` are recorded per physics step.
  void watch(dBodyID watched, std::vector<dBodyID> touchers) {
    watched_ = watched;
    touchers_ = std::move(touchers);
    touched_.assign(touchers_.size(), false);
  }
  bool touched(std::size_t i) const { return touched_[i]; }
  /// Whether `watched` touched anything outside `touchers` (the ground, a static wall, another
  /// body) in the last physics step.
  bool touched_other() const { return touched_other_; }

  /// One physics step of h: collide, step, clear contacts. Throws ode_support::OdeError.
  void step(double h) {
    h_ = h;
    std::fill(touched_.begin(), touched_.end(), false);
    touched_other_ = false;
    ode_support::ensure_thread_data();  // collision caches: this thread's
    dSpaceCollide(space_, this, &Scene::near);
    try {
      world_.step(h);
    } catch (...) {  // world_ poisoned itself; free the collision objects too
      if (contacts_) dJointGroupDestroy(contacts_);
      if (space_) dSpaceDestroy(space_);
      contacts_ = nullptr;
      space_ = nullptr;
      throw;
    }
    dJointGroupEmpty(contacts_);
  }

 private:
  static void near(void* data, dGeomID o1, dGeomID o2) {
    auto* s = static_cast<Scene*>(data);
    const dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
    if (!b1 && !b2) return;  // static vs static (basket walls vs ground)
    if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;  // jointed
    for (const auto& [a, b] : s->ignored_)
      if ((b1 == a && b2 == b) || (b1 == b && b2 == a)) return;
    dContact c[4];
    const int n = dCollide(o1, o2, 4, &c[0].geom, sizeof(dContact));
    if (n > 0 && s->watched_ && (b1 == s->watched_ || b2 == s->watched_)) {
      const dBodyID other = b1 == s->watched_ ? b2 : b1;  // null for a static geom
      bool toucher = false;
      for (std::size_t i = 0; i < s->touchers_.size(); ++i)
        if (other == s->touchers_[i]) s->touched_[i] = toucher = true;
      if (!toucher) s->touched_other_ = true;
    }
    for (int i = 0; i < n; ++i) {
      soft_contact(c[i], s->h_);
      dJointAttach(dJointCreateContact(s->world_.id(), s->contacts_, &c[i]), b1, b2);
    }
  }

  ode_support::World world_;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID ground_ = nullptr;
  double h_ = 0.005;
  std::vector<std::array<dBodyID, 2>> ignored_;
  dBodyID watched_ = nullptr;
  std::vector<dBodyID> touchers_;
  std::vector<bool> touched_;
  bool touched_other_ = false;
};

/// The wrist force/torque sensor: the tool fixed to the robot's last body by a joint with
/// feedback, read minus the tare taken at reset.
class WristSensor {
 public:
  void attach(dWorldID w, dBodyID robot, dBodyID tool) {
    joint_ = dJointCreateFixed(w, nullptr);
    dJointAttach(joint_, robot, tool);
    dJointSetFixed(joint_);
    dJointSetFeedback(joint_, &feedback_);
    tare_ = tare_t_ = {};
  }
  /// Force on the tool from the robot (N), world frame, minus the tare.
  Vec3 force() const { return {feedback_.f2[0] - tare_.x, feedback_.f2[1] - tare_.y, feedback_.f2[2] - tare_.z}; }
  Vec3 torque() const {
    return {feedback_.t2[0] - tare_t_.x, feedback_.t2[1] - tare_t_.y, feedback_.t2[2] - tare_t_.z};
  }
  void tare() {
    tare_ = {feedback_.f2[0], feedback_.f2[1], feedback_.f2[2]};
    tare_t_ = {feedback_.t2[0], feedback_.t2[1], feedback_.t2[2]};
  }
  /// Makes the joint a spring-damper for a physics step of h: stiffness k (N/m) and damping d
  /// (N s/m) on the translation. ODE applies one ERP and CFM to all six rows, so the rotation
  /// gets k N m/rad and d N m s/rad. The spring is implicit, so stable at any k and h (ODE's
  /// user guide, "How do I make a spring": ERP = h k / (h k + d), CFM = 1 / (h k + d)).
  void soften(double h, double k, double d) {
    dJointSetFixedParam(joint_, dParamERP, h * k / (h * k + d));
    dJointSetFixedParam(joint_, dParamCFM, 1.0 / (h * k + d));
  }

 private:
  dJointID joint_ = nullptr;
  dJointFeedback feedback_{};
  Vec3 tare_, tare_t_;
};

/// A control period's Cartesian velocity and yaw rate command: cut on an axis at the edge of
/// the reach box when it points out, and ramped from the previous period's over the physics
/// steps (an unramped stop gave wrist force spikes).
class CommandRamp {
 public:
  void reset() {
    from_ = to_ = {};
    yaw_rate_from_ = yaw_rate_to_ = 0;
  }
  /// The next period's command for a hand at `at`.
  void command(Vec3 v, double yaw_rate, Vec3 at, Vec3 lo, Vec3 hi) {
    from_ = to_;
    yaw_rate_from_ = yaw_rate_to_;
    auto cut = [](double v_, double x, double l, double h) {
      return (x <= l && v_ < 0) || (x >= h && v_ > 0) ? 0.0 : v_;
    };
    to_ = {cut(v.x, at.x, lo.x, hi.x), cut(v.y, at.y, lo.y, hi.y), cut(v.z, at.z, lo.z, hi.z)};
    yaw_rate_to_ = yaw_rate;
  }
  /// The set-points at physics step k of n (k = 1..n).
  Vec3 velocity(int k, int n) const {
    const double f = static_cast<double>(k) / n;
    return {from_.x + f * (to_.x - from_.x), from_.y + f * (to_.y - from_.y), from_.z + f * (to_.z - from_.z)};
  }
  double yaw_rate(int k, int n) const {
    const double f = static_cast<double>(k) / n;
    return yaw_rate_from_ + f * (yaw_rate_to_ - yaw_rate_from_);
  }

 private:
  Vec3 from_, to_;
  double yaw_rate_from_ = 0, yaw_rate_to_ = 0;
};

/// The flange with its Cartesian velocity and orientation motors and the wrist sensor joint.
class Flange {
 public:
  static constexpr double mass = 0.2;
  Vec3 reach_lo{-0.15, -0.15, 0.02}, reach_hi{0.15, 0.15, 0.35};
  /// The Cartesian controller's translational stiffness (N/m) and damping (N s/m). 0: the stiff
  /// velocity motor (FMax 100 N), which answers a command into an obstacle with up to 100 N
  /// within one physics step. > 0: an impedance controller like a compliant arm's: a set-point
  /// integrates the commanded velocity and the flange is pulled to it with
  /// F = stiffness (x_set - x) + damping (v_set - v) + the weight of flange and tool, each axis
  /// capped at 100 N; pushing into an obstacle at speed v raises the force by about
  /// stiffness * v per second.
  double stiffness = 0, damping = 0;
  /// Mass (kg) carried by the tool through other joints (fingers), for the weight compensation.
  double payload = 0;

  /// Creates the flange at `p` with heading `yaw`; `tool` is fixed to it through the sensor.
  void build(dWorldID w, Vec3 p, double yaw, dBodyID tool) {
    body_ = dBodyCreate(w);
    dMass m;
    dMassSetSphereTotal(&m, mass, 0.03);
    dBodySetMass(body_, &m);
    dBodySetPosition(body_, p.x, p.y, p.z);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, yaw);
    dBodySetRotation(body_, R);
    yaw_target_ = yaw;
    set_point_ = p;
    if (stiffness > 0) {
      lmotor_ = nullptr;
      dMass tm;
      dBodyGetMass(tool, &tm);
      dVector3 g;
      dWorldGetGravity(w, g);
      for (int i = 0; i < 3; ++i) weight_[i] = (mass + tm.mass + payload) * g[i];
    } else {
      lmotor_ = dJointCreateLMotor(w, nullptr);
      dJointAttach(lmotor_, body_, nullptr);
      dJointSetLMotorNumAxes(lmotor_, 3);
      dJointSetLMotorAxis(lmotor_, 0, 0, 1, 0, 0);
      dJointSetLMotorAxis(lmotor_, 1, 0, 0, 1, 0);
      dJointSetLMotorAxis(lmotor_, 2, 0, 0, 0, 1);
      for (int p_ : {dParamFMax, dParamFMax2, dParamFMax3}) dJointSetLMotorParam(lmotor_, p_, 100.0);
    }
    amotor_ = dJointCreateAMotor(w, nullptr);
    dJointAttach(amotor_, body_, nullptr);
    dJointSetAMotorMode(amotor_, dAMotorUser);
    dJointSetAMotorNumAxes(amotor_, 3);
    dJointSetAMotorAxis(amotor_, 0, 0, 1, 0, 0);
    dJointSetAMotorAxis(amotor_, 1, 0, 0, 1, 0);
    dJointSetAMotorAxis(amotor_, 2, 0, 0, 0, 1);
    for (int p_ : {dParamFMax, dParamFMax2, dParamFMax3}) dJointSetAMotorParam(amotor_, p_, 10.0);
    sensor_.attach(w, body_, tool);
    ramp_.reset();
  }

  /// The next control period's command (m/s, rad/s); the set-point is ramped to it.
  void command(Vec3 v, double yaw_rate) { ramp_.command(v, yaw_rate, position(), reach_lo, reach_hi); }

  /// Motor set-points for physics step k of n in the control period (k = 1..n).
  void apply(int k, int n, double h) {
    const Vec3 vs = ramp_.velocity(k, n);
    const double v_set[3] = {vs.x, vs.y, vs.z};
    if (lmotor_) {
      dJointSetLMotorParam(lmotor_, dParamVel, v_set[0]);
      dJointSetLMotorParam(lmotor_, dParamVel2, v_set[1]);
      dJointSetLMotorParam(lmotor_, dParamVel3, v_set[2]);
    } else {
      const dReal* x = dBodyGetPosition(body_);
      const dReal* v = dBodyGetLinearVel(body_);
      double* xs[3] = {&set_point_.x, &set_point_.y, &set_point_.z};
      double force[3];
      for (int i = 0; i < 3; ++i) {
        *xs[i] += v_set[i] * h;
        const double u = stiffness * (*xs[i] - x[i]) + damping * (v_set[i] - v[i]) - weight_[i];
        force[i] = std::fmin(std::fmax(u, -100.0), 100.0);
      }
      dBodyAddForce(body_, force[0], force[1], force[2]);
    }
    const double yaw_rate = ramp_.yaw_rate(k, n);
    yaw_target_ += yaw_rate * h;
    // Orientation error q_err = q q_target^-1 (world frame); drive its vector part to zero
    // (gain 20 /s) on top of the commanded yaw rate.
    const dReal* q = dBodyGetQuaternion(body_);  // w, x, y, z
    const double cw = std::cos(yaw_target_ / 2), sz = std::sin(yaw_target_ / 2);
    // q * conj(t) with t = (cw, 0, 0, sz)
    const double ew = q[0] * cw + q[3] * sz, ex = q[1] * cw - q[2] * sz, ey = q[2] * cw + q[1] * sz,
                 ez = q[3] * cw - q[0] * sz;
    const double sgn = ew < 0 ? -1.0 : 1.0, k_ = 20.0;
    dJointSetAMotorParam(amotor_, dParamVel, -k_ * 2 * sgn * ex);
    dJointSetAMotorParam(amotor_, dParamVel2, -k_ * 2 * sgn * ey);
    dJointSetAMotorParam(amotor_, dParamVel3, yaw_rate - k_ * 2 * sgn * ez);
  }

  /// Force on the tool from the flange (N), world frame, minus the tare.
  Vec3 force() const { return sensor_.force(); }
  Vec3 torque() const { return sensor_.torque(); }
  void tare() { sensor_.tare(); }
  Vec3 position() const {
    const dReal* p = dBodyGetPosition(body_);
    return {p[0], p[1], p[2]};
  }
  Vec3 velocity() const {
    const dReal* v = dBodyGetLinearVel(body_);
    return {v[0], v[1], v[2]};
  }
  double yaw() const {
    const dReal* R = dBodyGetRotation(body_);
    return std::atan2(R[4], R[0]);
  }
  dBodyID body() const { return body_; }

 private:
  dBodyID body_ = nullptr;
  dJointID lmotor_ = nullptr, amotor_ = nullptr;
  WristSensor sensor_;
  CommandRamp ramp_;
  Vec3 set_point_;
  double weight_[3] = {0, 0, 0};
  double yaw_target_ = 0;
};

}  // namespace robot
