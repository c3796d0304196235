// SPDX-License-Identifier: Apache-2.0
// A car's longitudinal dynamics with a five-speed gearbox, whose gears the state masks: the
// engine stalls below 1000 rpm and must not exceed 6500 rpm, so at each speed only some gears
// are valid (high gears are masked at low speed, low gears at high speed; first gear is always
// valid below its limit: the clutch slips at a standstill). The task: follow a target speed
// that changes every 6 s, at little engine speed (friction and fuel grow with rpm).
//
// Action: HybridSpace<Continuous<1>, Categorical<5>>: pedal in [-1, 1] (> 0 throttle, < 0
// brake) and the gear. Observation (4): speed / 20, target / 20, (target - speed) / 10, and
// the time left to the next target change (1 at a change, towards 0). 300 steps of dt 0.1 s;
// the episode ends by time limit (discount 1). Reward per step:
//   -|target - speed| / 10 - 0.1 (rpm / 6500)^2
// The action mask (TimeStep::action_mask, 5 entries) marks the valid gears at the current speed.
//
// `masked = false` gives the same car without masks, for a comparison: an invalid gear then
// disengages (no drive: the engine stalls or the rev limiter cuts in) and costs 0.5.
// `invalid_gears` counts the invalid gears chosen (an agent that honours the masks keeps it 0).
//
// The car's numbers are of an ordinary 1200 kg hatchback with a five-speed gearbox, chosen
// here (ratios 3.5, 2.1, 1.4, 1.0, 0.8, final drive 4.0, wheel radius 0.3 m, 200 N m peak at
// 3500 rpm, drag 0.5 rho c_d A = 0.396 kg/m, rolling resistance 0.012).
#pragma once

#include <hympo/hympo.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace gearbox {

struct Car {
  static constexpr int gears = 5;
  static constexpr std::array<double, gears> ratio = {3.5, 2.1, 1.4, 1.0, 0.8};
  static constexpr double final_drive = 4.0, wheel = 0.3, mass = 1200.0, efficiency = 0.9;
  static constexpr double peak_torque = 200.0, peak_rpm = 3500.0, stall_rpm = 1000.0, max_rpm = 6500.0;
  static constexpr double drag = 0.396, rolling = 0.012 * 1200.0 * 9.81, max_brake = 8000.0;
  static constexpr double dt = 0.1;

  /// Engine speed in gear g at speed v (m/s).
  static double rpm(int g, double v) {
    return v / wheel * ratio[static_cast<std::size_t>(g)] * final_drive * 60.0 / (2.0 * std::numbers::pi);
  }
  /// Gear g can be engaged at speed v: the engine neither stalls (first gear slips its clutch
  /// instead) nor over-revs.
  static bool valid(int g, double v) {
    const double r = rpm(g, v);
    return r <= max_rpm && (r >= stall_rpm || g == 0);
  }
  /// Full-throttle torque at engine speed r (a parabola through the peak, 0 at the limits).
  static double torque(double r) {
    const double x = (r - peak_rpm) / peak_rpm;
    return peak_torque * std::max(0.0, 1.0 - x * x);
  }
  /// One step of dt at pedal u in gear g (engaged: valid at v); returns the engine speed.
  static double step(double& v, double u, int g, bool engaged) {
    const double r = std::max(rpm(g, v), stall_rpm);
    double force = -drag * v * v - (v > 0 ? rolling : 0.0);
    if (u > 0 && engaged)
      force += u * torque(r) * ratio[static_cast<std::size_t>(g)] * final_drive * efficiency / wheel;
    if (u < 0) force += u * max_brake;
    v = std::max(0.0, v + dt * force / mass);
    return engaged ? r : 0.0;
  }
};

struct Gearbox {
  using action_space = hympo::HybridSpace<hympo::Continuous<1>, hympo::Categorical<Car::gears>>;
  static constexpr int episode_steps = 300, change_every = 60;
  static constexpr double min_target = 5.0, max_target = 35.0;

  bool masked = true;
  double v = 0, target = 0;
  int t = 0;
  std::int64_t invalid_gears = 0;
  hympo::Rng rng{0};

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = masked ? "gearbox" : "gearbox-unmasked";
    s.observation_dims = 4;
    s.action_low = hympo::VectorX::Constant(1, -1.0f);
    s.action_high = hympo::VectorX::Constant(1, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& r) {
    rng = hympo::Rng(r.uniform_int(std::uint64_t{1} << 40), 0x6ea5);
    v = 0;
    t = 0;
    target = rng.uniform(min_target, max_target);
    return time_step(hympo::StepType::first, 0.0);
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const int g = a.discrete[0];
    const bool ok = Car::valid(g, v);
    if (!ok) ++invalid_gears;
    const double r = Car::step(v, static_cast<double>(a.continuous(0)), g, ok);
    double reward = -std::abs(target - v) / 10.0 - 0.1 * (r / Car::max_rpm) * (r / Car::max_rpm);
    if (!ok) reward -= 0.5;
    ++t;
    if (t % change_every == 0) target = rng.uniform(min_target, max_target);
    return time_step(t >= episode_steps ? hympo::StepType::last : hympo::StepType::mid, reward);
  }
  /// The valid gears at speed v, as an action mask.
  static hympo::ChoiceMask mask_at(double v) {
    hympo::ChoiceMask m(Car::gears);
    for (int g = 0; g < Car::gears; ++g) m(g) = Car::valid(g, v) ? 1 : 0;
    return m;
  }
  hympo::VectorX observation() const {
    hympo::VectorX o(4);
    o << static_cast<float>(v / 20.0), static_cast<float>(target / 20.0), static_cast<float>((target - v) / 10.0),
        static_cast<float>(1.0 - static_cast<double>(t % change_every) / change_every);
    return o;
  }

 private:
  hympo::TimeStep time_step(hympo::StepType type, double reward) const {
    hympo::TimeStep ts{type, reward, 1.0, observation()};
    if (masked) ts.action_mask = mask_at(v);
    return ts;
  }
};
static_assert(hympo::Environment<Gearbox>);

/// A hand-written driver, the reference a learned policy is measured against: the pedal
/// proportional to the speed error (plus what holds the speed), and while accelerating the
/// valid gear of the most drive force, else the highest valid gear (the lowest rpm).
inline hympo::Action<Gearbox::action_space> scripted(const Gearbox& env) {
  hympo::Action<Gearbox::action_space> a;
  const double e = env.target - env.v;
  int best = 0, top = 0;
  double most = -1;
  for (int g = 0; g < Car::gears; ++g) {
    if (!Car::valid(g, env.v)) continue;
    top = g;
    const double f =
        Car::torque(std::max(Car::rpm(g, env.v), Car::stall_rpm)) * Car::ratio[static_cast<std::size_t>(g)];
    if (f > most) {
      most = f;
      best = g;
    }
  }
  a.discrete[0] = e > 1.0 ? best : top;
  a.continuous(0) = static_cast<float>(std::clamp(0.3 * e + 0.15, -1.0, 1.0));
  return a;
}

}  // namespace gearbox
