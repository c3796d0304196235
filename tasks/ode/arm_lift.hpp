// SPDX-License-Identifier: Apache-2.0
// Reach, grasp and lift a 5 cm cube from a basket: the paper's Sawyer task (section 5.2 and the
// appendix "Sawyer Manipulation Setup") in ODE with the Cartesian-velocity gripper of
// ../ode/gripper.hpp.
//
// From the paper: Cartesian velocity control of 3 linear velocities (max 0.07 m/s) and a
// rotational velocity about the vertical, plus the gripper (5 actions); a 5x5x5 cm cube in a
// basket of 20x20 cm base with inclined walls; 20 Hz; 600-step episodes ended early when the
// wrist force exceeds 15 N on any axis; observations of the arm, the gripper (positions,
// velocities, grasp signal), the wrist force-torque sensor and the cube pose; reward
// (reach + grasp + lift) / 3 with reach = 1 - tanh^2(atanh(sqrt 0.95) / 0.1 |d_r|),
// grasp = the gripper's grasp signal, lift = 1 - tanh^2(atanh(sqrt 0.95) / h_max |h_c - h_max|),
// h_max = 0.15 m.
// Our choices: cube 0.1 kg (the notes' grasp tests), mu 1; basket walls 8 cm, tilted 30 degrees
// outward; the cube starts at rest anywhere within +-5 cm of the basket's centre with a random
// yaw, the hand 16-20 cm above the floor within +-3 cm, the gripper open; the yaw rate command
// is at most 0.5 rad/s; fingers move at up to 0.1 m/s with 20 N grip force, 8 cm opening;
// u_gripper = +1 opens, -1 closes. The grasp signal (the Robotiq gripper's object detection) is
// on when both fingers touch the cube while the gripper closes and the cube holds them apart
// (opening above half the cube's size: fingers stalled on the object, not closed on its top). h_c is the height of the
// cube's bottom face above the floor. Wrist forces are tared at reset and read at the control rate (the notes: substep
// peaks of 6-9 N when fingers close are not what a 20 Hz sensor reports). Physics: dWorldStep, 10 steps of 5 ms per
// control step (the grasp held with 0.000 mm slip at 5 ms in the notes' tests).
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "arm_hand.hpp"
#include "gripper.hpp"

namespace arm_lift {

struct Params {
  double max_speed = 0.07, max_yaw_rate = 0.5;
  double finger_speed = 0.1, grip_force = 20.0, max_opening = 0.08;
  double cube_size = 0.05, cube_mass = 0.1;
  double h_max = 0.15, force_limit = 15.0;
  /// The arm's Cartesian impedance (robot::Flange), as in peg-in-hole: 1000 N/m, damped near
  /// critically for the 0.6 kg of flange, palm and fingers. 0 gives the stiff velocity motor.
  double stiffness = 1000.0, damping = 50.0;
  double physics_dt = 0.005;
  int substeps = 10;
  int episode_steps = 600;
  /// The robot behind the hand: false, the Cartesian flange (robot::Flange, the fast default);
  /// true, the articulated Sawyer arm (sawyer::ArmHand, tasks/ode/arm_hand.hpp), whose joint
  /// positions and velocities extend the observation by 14.
  bool arm = false;
};

class ArmLift {
 public:
  using action_space = hympo::Continuous<5>;  // vx, vy, vz, yaw rate, gripper
  static constexpr double dt = 0.05;
  static constexpr int observation_dims = 28;      ///< with the flange
  static constexpr int arm_observation_dims = 42;  ///< with the arm: + 7 joint angles, 7 rates
  // Tool geometry: palm 8 x 4 x 2 cm (0.3 kg) centred on the flange; fingers 1 x 2 x 6 cm
  // (0.05 kg) below it, sliding along the palm's x axis.
  static constexpr double palm_x = 0.08, palm_y = 0.04, palm_z = 0.02, palm_mass = 0.3;
  static constexpr double finger_x = 0.01, finger_y = 0.02, finger_z = 0.06, finger_mass = 0.05;
  static constexpr double pinch_below_flange = palm_z / 2 + finger_z - 0.015;  // 1.5 cm above the tips

  explicit ArmLift(Params p = {}) : p_(p) {}
  ArmLift(const ArmLift& o) : p_(o.p_) {}  // a copy starts unbuilt
  ArmLift& operator=(const ArmLift& o) {
    p_ = o.p_;
    scene_.destroy();
    return *this;
  }
  const Params& params() const { return p_; }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "arm-lift";
    s.observation_dims = p_.arm ? arm_observation_dims : observation_dims;
    s.action_low = hympo::VectorX::Constant(5, -1);
    s.action_high = hympo::VectorX::Constant(5, 1);
    return s;
  }

  /// What "do nothing" means for this task: hold still with the gripper open, as reset leaves
  /// it. Meta actions start from it (ActOrRepeat's first repeat; Discretize maps the gripper's
  /// +1 to its "open" bin), so an episode does not begin by closing the fingers.
  hympo::Action<action_space> neutral_action() const {
    hympo::Action<action_space> a;
    a.continuous << 0, 0, 0, 0, 1;
    return a;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    const robot::Vec3 cube{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0};
    const double cube_yaw = rng.uniform(0.0, std::numbers::pi / 2);
    const robot::Vec3 hand{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(0.16, 0.20)};
    return reset_to(hand, 0.0, p_.max_opening, cube, cube_yaw);
  }

  /// Hand (flange) position and yaw, finger opening, cube position (x, y; it rests on the
  /// floor) and yaw set directly (tests, demonstrations).
  hympo::TimeStep reset_to(robot::Vec3 hand, double hand_yaw, double opening, robot::Vec3 cube, double cube_yaw) {
    build(hand, hand_yaw, opening, cube, cube_yaw);
    t_ = 0;
    grasp_ = false;
    closing_ = false;
    // Settle for one control period with zero command, then tare the wrist sensor.
    hympo::Action<action_space> hold;
    hold.continuous(4) = opening >= p_.max_opening ? 1.0f : 0.0f;
    physics(hold);
    if (p_.arm)
      arm_.tare();
    else
      flange_.tare();
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    if (!scene_) throw hympo::EnvironmentError("arm-lift: step() before reset() (or after an ODE error)");
    for (int i = 0; i < 5; ++i)
      if (!std::isfinite(a.continuous(i)))
        throw hympo::EnvironmentError("arm-lift: action " + std::to_string(i) + " is NaN or inf");
    physics(a);
    ++t_;
    const robot::Vec3 f = wrist_force();
    const bool over =
        std::abs(f.x) > p_.force_limit || std::abs(f.y) > p_.force_limit || std::abs(f.z) > p_.force_limit;
    const double r = reward();
    if (over) return {hympo::StepType::last, r, 0.0, observation()};
    return {t_ >= p_.episode_steps ? hympo::StepType::last : hympo::StepType::mid, r, 1.0, observation()};
  }

  // ---- Reward terms and sensors ----
  double reach_reward() const { return robot::tanh_reward(pinch_distance(), 0.1); }
  double lift_reward() const { return robot::tanh_reward(cube_height() - p_.h_max, p_.h_max); }
  double reward() const { return (reach_reward() + (grasp_ ? 1.0 : 0.0) + lift_reward()) / 3.0; }
  bool grasp() const { return grasp_; }
  /// The cube is held: in the last physics step both fingers touched it and it touched nothing
  /// but the gripper (fingers, palm), so no floor, basket wall or arm link carries it. The lift
  /// protocol counts a success only with it (a cube pinned to a wall or balanced on a finger
  /// is not lifted).
  bool held() const { return scene_.touched(0) && scene_.touched(1) && !scene_.touched_other(); }
  /// Height of the cube's bottom face above the floor (its lowest corner).
  double cube_height() const {
    const dReal* p = dBodyGetPosition(cube_);
    const dReal* R = dBodyGetRotation(cube_);
    const double h = p_.cube_size / 2;
    // lowest corner: centre z - h (|R20| + |R21| + |R22|)
    return p[2] - h * (std::abs(R[8]) + std::abs(R[9]) + std::abs(R[10]));
  }
  robot::Vec3 pinch() const {
    dVector3 w;
    dBodyGetRelPointPos(palm_, 0, 0, -pinch_below_flange, w);
    return {w[0], w[1], w[2]};
  }
  double pinch_distance() const {
    const robot::Vec3 q = pinch();
    const dReal* c = dBodyGetPosition(cube_);
    return std::sqrt((q.x - c[0]) * (q.x - c[0]) + (q.y - c[1]) * (q.y - c[1]) + (q.z - c[2]) * (q.z - c[2]));
  }
  double opening() const { return opening0_ + dJointGetSliderPosition(right_) + dJointGetSliderPosition(left_); }
  robot::Vec3 wrist_force() const { return p_.arm ? arm_.force() : flange_.force(); }
  robot::Vec3 hand() const { return p_.arm ? arm_.position() : flange_.position(); }
  /// The arm (when Params::arm), for tests and logs.
  const sawyer::ArmHand& arm() const { return arm_; }
  robot::Vec3 cube() const {
    const dReal* c = dBodyGetPosition(cube_);
    return {c[0], c[1], c[2]};
  }
  long ode_messages() const { return ode_support::messages(); }
  /// The collision space (every geom of the scene; a recording draws it), after a reset.
  dSpaceID space() const { return scene_.space(); }

 private:
  void build(robot::Vec3 hand, double hand_yaw, double opening, robot::Vec3 cube, double cube_yaw) {
    const dWorldID w = scene_.create();
    const dSpaceID s = scene_.space();
    // Basket: 20 x 20 cm base (the floor), four walls 8 cm high tilted 30 degrees outward.
    constexpr double half = 0.10, wall_h = 0.08, wall_t = 0.01, tilt = std::numbers::pi / 6;
    const double cx = half + std::sin(tilt) * wall_h / 2 + wall_t / 2, cz = std::cos(tilt) * wall_h / 2;
    const double len = 2 * half + 2 * std::sin(tilt) * wall_h + 0.02;
    robot::static_box(s, {wall_t, len, wall_h}, {cx, 0, cz}, 0, 1, tilt);
    robot::static_box(s, {wall_t, len, wall_h}, {-cx, 0, cz}, 0, 1, -tilt);
    robot::static_box(s, {len, wall_t, wall_h}, {0, cx, cz}, 1, 0, -tilt);
    robot::static_box(s, {len, wall_t, wall_h}, {0, -cx, cz}, 1, 0, tilt);
    // Cube.
    cube_ = dBodyCreate(w);
    dMass m;
    dMassSetBoxTotal(&m, p_.cube_mass, p_.cube_size, p_.cube_size, p_.cube_size);
    dBodySetMass(cube_, &m);
    dBodySetPosition(cube_, cube.x, cube.y, p_.cube_size / 2);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, cube_yaw);
    dBodySetRotation(cube_, R);
    dGeomSetBody(dCreateBox(s, p_.cube_size, p_.cube_size, p_.cube_size), cube_);
    // Palm and fingers, built at yaw 0 around the origin then placed.
    dRFromAxisAndAngle(R, 0, 0, 1, hand_yaw);
    const double c = std::cos(hand_yaw), sn = std::sin(hand_yaw);
    palm_ = dBodyCreate(w);
    dMassSetBoxTotal(&m, palm_mass, palm_x, palm_y, palm_z);
    dBodySetMass(palm_, &m);
    dBodySetPosition(palm_, hand.x, hand.y, hand.z);
    dBodySetRotation(palm_, R);
    dGeomSetBody(dCreateBox(s, palm_x, palm_y, palm_z), palm_);
    opening0_ = std::fmin(std::fmax(opening, 0.0), p_.max_opening);
    const double fz = hand.z - palm_z / 2 - finger_z / 2, off = opening0_ / 2 + finger_x / 2;
    auto finger = [&](double side) {
      dBodyID b = dBodyCreate(w);
      dMassSetBoxTotal(&m, finger_mass, finger_x, finger_y, finger_z);
      dBodySetMass(b, &m);
      dBodySetPosition(b, hand.x + side * off * c, hand.y + side * off * sn, fz);
      dBodySetRotation(b, R);
      dGeomSetBody(dCreateBox(s, finger_x, finger_y, finger_z), b);
      dJointID j = dJointCreateSlider(w, nullptr);
      dJointAttach(j, b, palm_);
      dJointSetSliderAxis(j, side * c, side * sn, 0);  // + opens
      dJointSetSliderParam(j, dParamLoStop, -opening0_ / 2);
      dJointSetSliderParam(j, dParamHiStop, (p_.max_opening - opening0_) / 2);
      dJointSetSliderParam(j, dParamFMax, p_.grip_force);
      return std::pair{b, j};
    };
    std::tie(right_body_, right_) = finger(1.0);
    std::tie(left_body_, left_) = finger(-1.0);
    scene_.ignore_pair(left_body_, right_body_);
    scene_.watch(cube_, {left_body_, right_body_, palm_});
    if (p_.arm) {
      arm_.stiffness = p_.stiffness;
      arm_.damping = p_.damping;
      arm_.payload = 2 * finger_mass;
      arm_.build(w, hand, hand_yaw, palm_);
      return;
    }
    flange_.stiffness = p_.stiffness;
    flange_.damping = p_.damping;
    flange_.payload = 2 * finger_mass;
    flange_.build(w, hand, hand_yaw, palm_);
  }

  void physics(const hympo::Action<action_space>& a) {
    auto clip = [](float x) { return std::fmin(std::fmax(static_cast<double>(x), -1.0), 1.0); };
    const robot::Vec3 v{clip(a.continuous(0)) * p_.max_speed, clip(a.continuous(1)) * p_.max_speed,
                        clip(a.continuous(2)) * p_.max_speed};
    if (p_.arm)
      arm_.command(v, clip(a.continuous(3)) * p_.max_yaw_rate);
    else
      flange_.command(v, clip(a.continuous(3)) * p_.max_yaw_rate);
    const double g = clip(a.continuous(4));
    closing_ = g < 0;
    for (dJointID j : {left_, right_}) dJointSetSliderParam(j, dParamVel, g * p_.finger_speed);
    try {
      for (int k = 1; k <= p_.substeps; ++k) {
        if (p_.arm)
          arm_.apply(k, p_.substeps, p_.physics_dt);
        else
          flange_.apply(k, p_.substeps, p_.physics_dt);
        scene_.step(p_.physics_dt);
      }
    } catch (const ode_support::OdeError& e) {
      throw hympo::EnvironmentError(std::string("arm-lift: ") + e.what() + " (the world is rebuilt on reset)");
    }
    for (dBodyID b : {cube_, palm_, left_body_, right_body_, p_.arm ? arm_.body() : flange_.body()})
      if (!robot::finite_body(b)) {
        scene_.poison();
        throw hympo::EnvironmentError(
            "arm-lift: the simulated state became NaN or inf (the world is rebuilt on reset)");
      }
    // The gripper's object detection: closing, both fingers on the cube, and held apart by it
    // (stalled at more than half the cube's size). Without the last condition, closed fingers
    // pressed onto the cube's top face lit the signal: the discrete-gripper policies of 150k-step
    // runs did that in 7 of 8 episodes, for a third of the full reward without ever lifting.
    grasp_ = closing_ && scene_.touched(0) && scene_.touched(1) && opening() > 0.5 * p_.cube_size;
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(p_.arm ? arm_observation_dims : observation_dims);
    const robot::Vec3 h = hand(), v = p_.arm ? arm_.velocity() : flange_.velocity(), f = wrist_force(),
                      tq = p_.arm ? arm_.torque() : flange_.torque();
    const double yaw = p_.arm ? arm_.yaw() : flange_.yaw();
    const dReal* cp = dBodyGetPosition(cube_);
    const dReal* cq = dBodyGetQuaternion(cube_);
    const dReal* cv = dBodyGetLinearVel(cube_);
    const robot::Vec3 q = pinch();
    const double rel[3] = {cp[0] - q.x, cp[1] - q.y, cp[2] - q.z};
    const double open_rate = dJointGetSliderPositionRate(left_) + dJointGetSliderPositionRate(right_);
    const double values[observation_dims] = {h.x,
                                             h.y,
                                             h.z,
                                             v.x / p_.max_speed,
                                             v.y / p_.max_speed,
                                             v.z / p_.max_speed,
                                             std::sin(yaw),
                                             std::cos(yaw),
                                             opening() / p_.max_opening,
                                             open_rate / p_.finger_speed,
                                             grasp_ ? 1.0 : 0.0,
                                             f.x / p_.force_limit,
                                             f.y / p_.force_limit,
                                             f.z / p_.force_limit,
                                             tq.x,
                                             tq.y,
                                             tq.z,
                                             cp[0],
                                             cp[1],
                                             cp[2],
                                             cq[0],
                                             cq[1],
                                             cq[2],
                                             cq[3],
                                             rel[0],
                                             rel[1],
                                             rel[2],
                                             cv[2] / p_.max_speed};
    for (int i = 0; i < observation_dims; ++i) o(i) = static_cast<float>(values[i]);
    if (p_.arm) arm_.write_joints(o, observation_dims);  // the paper's arm observations
    return o;
  }

  Params p_;
  robot::Scene scene_;
  robot::Flange flange_;
  sawyer::ArmHand arm_;
  dBodyID cube_ = nullptr, palm_ = nullptr, left_body_ = nullptr, right_body_ = nullptr;
  dJointID left_ = nullptr, right_ = nullptr;
  double opening0_ = 0;
  bool grasp_ = false, closing_ = false;
  int t_ = 0;
};

}  // namespace arm_lift
