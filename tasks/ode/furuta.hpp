// SPDX-License-Identifier: Apache-2.0
// Furuta pendulum (rotary inverted pendulum) in ODE 0.16, with the Quanser QUBE-Servo 2's
// rotary pendulum module and the paper's tasks (appendix "Furuta Pendulum").
//
// Parameters (../shared/notes/physics-engines.md section 3.1 and its sources: the Qube-Servo 3
// user manual table 2.2 and the QUBE-Servo 2 courseware file qube2_rotpen_param.m):
//   arm    m_r 0.095 kg, L_r 0.085 m (pivot to end), viscous damping D_r 0.0015 N m s/rad
//   pendulum m_p 0.024 kg, L_p 0.129 m (centre of mass at L_p / 2), D_p 0.0005 N m s/rad
//   motor rotor J_m 4.0e-6 and hub J_h 0.6e-6 kg m^2 on the arm's axis
// Links are boxes 6 mm square (the rods' cross-section). The motor is a velocity servo (the
// paper: "the agent controls the speed setpoint for the velocity controller"): an ODE hinge
// motor tracking u * v_max with u in [-1, 1] under a torque limit. v_max = 20 rad/s and the
// torque limit 0.1 N m are our choices (the notes measured that swing-up within one episode
// needs v_max >= 10 rad/s; 0.05 N m is the 10 V stall torque k_t 10 / R_m of the QUBE's motor,
// 0.1 N m that of its 15 V maximum with margin). 100 Hz control in 10 physics steps of 1 ms
// (dWorldStep: reproducible; QuickStep is not and fails with thin-rod inertias).
//
// Angles: theta is the arm, 0 = pointing to the front, pi = back; alpha is the pendulum,
// 0 = hanging, pi = upright. The paper writes alpha for the arm and beta for the pendulum
// measured from upright; here beta = wrap(alpha - pi).
// Observation: sin theta, cos theta, sin alpha, cos alpha, theta rate, alpha rate.
// Episodes: 1000 steps; a pendulum faster than 30 rad/s ends the episode (the paper terminates
// "to protect the pendulum joint" without a number; 30 rad/s is 1.4 times the bottom speed at
// upright energy, our choice) as a true terminal (discount 0).
// Reset: the arm pointing to the front and the pendulum hanging at rest, each angle perturbed by
// U(-2, 2) degrees (a real reset is not exact).
// Tasks:
//   sparse_back:  r = 1 if |wrap(theta - pi)| < 15 deg and |beta| < 5 deg, else 0
//   sparse_front: r = 1 if |wrap(theta)| < 15 deg and |beta| < 5 deg, else 0
//   shaped:       r = r_pos r_vel r_action, r_pos = 1 - tanh^2(atanh(sqrt(0.95)) / 0.1 |1 - cos beta|),
//                 r_vel = exp(-0.05 |(theta rate, alpha rate)|), r_action = exp(-0.1 |u|)
//                 (the appendix writes e_pos = 1 - cos(alpha) with alpha its arm angle and calls
//                 it "the pendulum angle error"; the pendulum's angle is what the text means, and
//                 what makes the task "balancing the pendulum anywhere").
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "ode_world.hpp"

namespace furuta {

struct Params {
  double arm_mass = 0.095, arm_length = 0.085, arm_damping = 0.0015;
  double pendulum_mass = 0.024, pendulum_length = 0.129, pendulum_damping = 0.0005;
  double rotor_inertia = 4.0e-6 + 0.6e-6;  ///< motor rotor + hub, on the arm's axis
  double rod_width = 0.006;
  double max_speed = 20.0;  ///< velocity set-point at u = 1 (rad/s)
  double max_torque = 0.1;  ///< servo torque limit (N m); 0 = no motor (a free arm)
  double gravity = 9.81;
  double physics_dt = 0.001;
  int substeps = 10;  ///< physics steps per 10 ms control step
  int episode_steps = 1000;
  double max_pendulum_speed = 30.0;  ///< faster ends the episode
  double reset_noise = 2.0 * std::numbers::pi / 180.0;
};

enum class Task { sparse_back, sparse_front, shaped };

inline const char* task_name(Task t) {
  switch (t) {
    case Task::sparse_back:
      return "furuta-sparse-back";
    case Task::sparse_front:
      return "furuta-sparse-front";
    case Task::shaped:
      return "furuta-shaped";
  }
  return "furuta";
}

class Furuta {
 public:
  using action_space = hympo::Continuous<1>;
  static constexpr double dt = 0.01;

  explicit Furuta(Task task = Task::sparse_back, Params p = {}) : task_(task), p_(p) {}
  Furuta(const Furuta& o) : task_(o.task_), p_(o.p_) {}  // a copy starts unbuilt: reset() builds it
  Furuta& operator=(const Furuta& o) {
    task_ = o.task_;
    p_ = o.p_;
    world_.destroy();
    return *this;
  }

  const Params& params() const { return p_; }
  Task task() const { return task_; }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = task_name(task_);
    s.observation_dims = 6;
    s.action_low = hympo::VectorX::Constant(1, -1);
    s.action_high = hympo::VectorX::Constant(1, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    const double n = p_.reset_noise;
    const double theta = rng.uniform(-n, n), alpha = rng.uniform(-n, n);
    return reset_to(theta, alpha, 0, 0);
  }

  /// The state set directly (tests, demonstrations): arm angle and rate, pendulum angle and rate.
  hympo::TimeStep reset_to(double theta, double alpha, double theta_rate, double alpha_rate) {
    build();
    place(theta, alpha, theta_rate, alpha_rate);
    t_ = 0;
    u_ = 0;
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    if (!world_)
      throw hympo::EnvironmentError(std::string(task_name(task_)) + ": step() before reset() (or after an ODE error)");
    const double u = static_cast<double>(a.continuous(0));
    if (!std::isfinite(u))
      throw hympo::EnvironmentError(std::string(task_name(task_)) + ": the velocity set-point is NaN or inf");
    u_ = std::fmin(std::fmax(u, -1.0), 1.0);
    dJointSetHingeParam(arm_joint_, dParamVel, u_ * p_.max_speed);
    try {
      for (int s = 0; s < p_.substeps; ++s) {
        dJointAddHingeTorque(arm_joint_, -p_.arm_damping * dJointGetHingeAngleRate(arm_joint_));
        dJointAddHingeTorque(pend_joint_, -p_.pendulum_damping * dJointGetHingeAngleRate(pend_joint_));
        world_.step(p_.physics_dt);
      }
    } catch (const ode_support::OdeError& e) {
      throw hympo::EnvironmentError(std::string(task_name(task_)) + ": " + e.what() +
                                    " (the world is rebuilt on reset)");
    }
    if (!finite_state()) {
      world_.poison();  // never step a world holding NaN: ODE would abort later
      throw hympo::EnvironmentError(std::string(task_name(task_)) +
                                    ": the simulated state became NaN or inf (the world is rebuilt on reset)");
    }
    ++t_;
    const bool too_fast = std::abs(alpha_rate()) > p_.max_pendulum_speed;
    const double r = too_fast ? 0.0 : reward();
    if (too_fast) return {hympo::StepType::last, r, 0.0, observation()};
    return {t_ >= p_.episode_steps ? hympo::StepType::last : hympo::StepType::mid, r, 1.0, observation()};
  }

  double theta() const { return dJointGetHingeAngle(arm_joint_); }
  double alpha() const { return pend_sign * dJointGetHingeAngle(pend_joint_); }
  double theta_rate() const { return dJointGetHingeAngleRate(arm_joint_); }
  double alpha_rate() const { return pend_sign * dJointGetHingeAngleRate(pend_joint_); }
  /// beta of the paper: the pendulum's angle from upright.
  double beta() const { return ode_support::wrap(alpha() - std::numbers::pi); }

  double reward() const {
    constexpr double deg = std::numbers::pi / 180.0;
    switch (task_) {
      case Task::sparse_back:
        return std::abs(ode_support::wrap(theta() - std::numbers::pi)) < 15 * deg && std::abs(beta()) < 5 * deg ? 1.0
                                                                                                                : 0.0;
      case Task::sparse_front:
        return std::abs(ode_support::wrap(theta())) < 15 * deg && std::abs(beta()) < 5 * deg ? 1.0 : 0.0;
      case Task::shaped: {
        const double k = std::atanh(std::sqrt(0.95)) / 0.1;
        const double th = std::tanh(k * std::abs(1.0 - std::cos(beta())));
        const double r_pos = 1.0 - th * th;
        const double r_vel = std::exp(-0.05 * std::hypot(theta_rate(), alpha_rate()));
        const double r_action = std::exp(-0.1 * std::abs(u_));
        return r_pos * r_vel * r_action;
      }
    }
    return 0.0;
  }

  /// Total mechanical energy (J), potential measured from the pivot height.
  double energy() const {
    double e = 0;
    for (dBodyID b : {arm_, pend_}) {
      dMass m;
      dBodyGetMass(b, &m);
      const dReal* v = dBodyGetLinearVel(b);
      const dReal* w = dBodyGetAngularVel(b);
      const dReal* R = dBodyGetRotation(b);
      double wb[3];  // body-frame angular velocity R^T w
      for (int i = 0; i < 3; ++i) wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
      double rot = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rot += wb[i] * m.I[i * 4 + j] * wb[j];
      e += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * rot +
           m.mass * p_.gravity * dBodyGetPosition(b)[2];
    }
    return e;
  }

  /// Arm inertia about its axis (pivot) and the pendulum's principal inertias about its centre,
  /// as built (for the analytic model in the tests).
  double arm_axis_inertia() const {
    const double L = p_.arm_length, w = p_.rod_width, m = p_.arm_mass;
    return m * (L * L + w * w) / 12 + m * L * L / 4 + p_.rotor_inertia;
  }
  /// Pendulum inertia about its centre: about the arm axis (x), across (y), along the rod (z).
  void pendulum_inertia(double& ixx, double& iyy, double& izz) const {
    const double L = p_.pendulum_length, w = p_.rod_width, m = p_.pendulum_mass;
    ixx = iyy = m * (w * w + L * L) / 12;
    izz = m * (w * w + w * w) / 12;
  }

  /// The arm's and the pendulum's bodies (null before the first reset), for recordings.
  dBodyID arm_body() const { return arm_; }
  dBodyID pendulum_body() const { return pend_; }

  /// Tests only: puts NaN into the pendulum's angular velocity, as a diverging model would.
  void corrupt_for_test() { dBodySetAngularVel(pend_, std::nan(""), 0, 0); }

 private:
  // ODE's hinge angle for dJointAttach(j, pend, arm) with axis +x grows when the pendulum
  // turns about -x relative to the arm; alpha is measured about +x.
  static constexpr double pend_sign = 1.0;

  void build() {
    const dWorldID w = world_.create();
    dWorldSetGravity(w, 0, 0, -p_.gravity);
    dWorldSetCFM(w, 1e-10);
    const double L = p_.arm_length, Lp = p_.pendulum_length, wd = p_.rod_width;
    arm_ = dBodyCreate(w);
    dMass m;
    dMassSetBoxTotal(&m, p_.arm_mass, L, wd, wd);
    m.I[2 * 4 + 2] += p_.rotor_inertia;  // a massless disc on the axis: no parallel-axis term
    dBodySetMass(arm_, &m);
    dBodySetPosition(arm_, L / 2, 0, 0);
    pend_ = dBodyCreate(w);
    dMassSetBoxTotal(&m, p_.pendulum_mass, wd, wd, Lp);
    dBodySetMass(pend_, &m);
    dBodySetPosition(pend_, L, 0, -Lp / 2);
    arm_joint_ = dJointCreateHinge(w, nullptr);
    dJointAttach(arm_joint_, arm_, nullptr);
    dJointSetHingeAnchor(arm_joint_, 0, 0, 0);
    dJointSetHingeAxis(arm_joint_, 0, 0, 1);
    dJointSetHingeParam(arm_joint_, dParamFMax, p_.max_torque);
    dJointSetHingeParam(arm_joint_, dParamVel, 0);
    pend_joint_ = dJointCreateHinge(w, nullptr);
    dJointAttach(pend_joint_, pend_, arm_);
    dJointSetHingeAnchor(pend_joint_, L, 0, 0);
    dJointSetHingeAxis(pend_joint_, 1, 0, 0);
  }

  // Moves the bodies (built at theta = alpha = 0, which the hinges take as their zero) to a
  // state and gives them the matching velocities.
  void place(double theta, double alpha, double theta_rate, double alpha_rate) {
    const double L = p_.arm_length, lc = p_.pendulum_length / 2;
    const double c = std::cos(theta), s = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
    // e1 = arm direction, e2 = z x e1.
    const double e1[3] = {c, s, 0}, e2[3] = {-s, c, 0};
    dMatrix3 Ra;
    dRFromAxisAndAngle(Ra, 0, 0, 1, theta);
    dBodySetRotation(arm_, Ra);
    dBodySetPosition(arm_, L / 2 * c, L / 2 * s, 0);
    dBodySetAngularVel(arm_, 0, 0, theta_rate);
    dBodySetLinearVel(arm_, L / 2 * theta_rate * e2[0], L / 2 * theta_rate * e2[1], 0);
    // Pendulum: R = Rz(theta) Rx(alpha); centre = L e1 + lc (sin(alpha) e2 - cos(alpha) z).
    dMatrix3 Rx, Rp;
    dRFromAxisAndAngle(Rx, 1, 0, 0, alpha);
    dMultiply0(Rp, Ra, Rx, 3, 3, 3);
    dBodySetRotation(pend_, Rp);
    const double r[3] = {lc * sa * e2[0], lc * sa * e2[1], -lc * ca};  // centre - tip
    dBodySetPosition(pend_, L * c + r[0], L * s + r[1], r[2]);
    const double wp[3] = {alpha_rate * e1[0], alpha_rate * e1[1], theta_rate};
    const double vt[3] = {L * theta_rate * e2[0], L * theta_rate * e2[1], 0};
    dBodySetAngularVel(pend_, wp[0], wp[1], wp[2]);
    dBodySetLinearVel(pend_, vt[0] + wp[1] * r[2] - wp[2] * r[1], vt[1] + wp[2] * r[0] - wp[0] * r[2],
                      vt[2] + wp[0] * r[1] - wp[1] * r[0]);
  }

  bool finite_state() const {
    for (dBodyID b : {arm_, pend_}) {
      const dReal* x = dBodyGetPosition(b);
      const dReal* v = dBodyGetLinearVel(b);
      const dReal* w = dBodyGetAngularVel(b);
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite(x[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
    }
    return true;
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(6);
    const double th = theta(), al = alpha();
    o << static_cast<float>(std::sin(th)), static_cast<float>(std::cos(th)), static_cast<float>(std::sin(al)),
        static_cast<float>(std::cos(al)), static_cast<float>(theta_rate()), static_cast<float>(alpha_rate());
    return o;
  }

  Task task_;
  Params p_;
  ode_support::World world_;
  dBodyID arm_ = nullptr, pend_ = nullptr;
  dJointID arm_joint_ = nullptr, pend_joint_ = nullptr;
  double u_ = 0;
  int t_ = 0;
};

}  // namespace furuta
