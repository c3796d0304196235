// SPDX-License-Identifier: Apache-2.0
// The Furuta model against independent physics (its Lagrangian equations of motion, the
// physical pendulum's period), its tasks, and the ODE support: errors become exceptions and the
// environment rebuilds its world; parallel worlds are reproducible.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "furuta.hpp"
#include "tolerance.hpp"

using furuta::Furuta;
using furuta::Params;
using furuta::Task;

namespace {

// The Furuta pendulum's equations of motion from its Lagrangian (theta: arm about z with
// inertia J about the pivot; alpha: pendulum about the arm's axis, 0 hanging; the pendulum a
// rigid body with principal inertias Ixx (about the arm axis), Iyy, Izz (along the rod) about
// its centre at lc from the tip of an arm of length L):
//   M11 = J + m L^2 + (m lc^2 + Iyy) sin^2 a + Izz cos^2 a,  M12 = m L lc cos a,  M22 = m lc^2 + Ixx
//   M11 th'' + M12 a'' = -dM11 a' th' - dM12 a'^2
//   M12 th'' + M22 a'' = dM11 th'^2 / 2 - m g lc sin a
// with dM11 = 2 (m lc^2 + Iyy - Izz) sin a cos a, dM12 = -m L lc sin a. No motor, no damping.
struct Analytic {
  double J, m, L, lc, Ixx, Iyy, Izz, g;
  std::array<double, 4> f(const std::array<double, 4>& x) const {  // x = th, a, th', a'
    const double a = x[1], th_d = x[2], a_d = x[3], s = std::sin(a), c = std::cos(a);
    const double M11 = J + m * L * L + (m * lc * lc + Iyy) * s * s + Izz * c * c, M12 = m * L * lc * c,
                 M22 = m * lc * lc + Ixx;
    const double dM11 = 2 * (m * lc * lc + Iyy - Izz) * s * c, dM12 = -m * L * lc * s;
    const double r1 = -dM11 * a_d * th_d - dM12 * a_d * a_d, r2 = 0.5 * dM11 * th_d * th_d - m * g * lc * s;
    const double det = M11 * M22 - M12 * M12;
    return {th_d, a_d, (r1 * M22 - M12 * r2) / det, (M11 * r2 - M12 * r1) / det};
  }
  std::array<double, 4> rk4(std::array<double, 4> x, double h) const {
    auto add = [](std::array<double, 4> a, const std::array<double, 4>& b, double k) {
      for (int i = 0; i < 4; ++i) a[static_cast<std::size_t>(i)] += k * b[static_cast<std::size_t>(i)];
      return a;
    };
    const auto k1 = f(x), k2 = f(add(x, k1, h / 2)), k3 = f(add(x, k2, h / 2)), k4 = f(add(x, k3, h));
    for (std::size_t i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return x;
  }
};

Params free_arm() {
  Params p;
  p.max_torque = 0;  // no motor
  p.arm_damping = p.pendulum_damping = 0;
  p.max_pendulum_speed = 1e9;
  return p;
}

hympo::Action<Furuta::action_space> act(double u) {
  hympo::Action<Furuta::action_space> a;
  a.continuous(0) = static_cast<float>(u);
  return a;
}

}  // namespace

TEST_CASE("Furuta: a free arm follows the Lagrangian equations of motion", "[furuta]") {
  Furuta env(Task::sparse_back, free_arm());
  const Params& p = env.params();
  Analytic model{env.arm_axis_inertia(), p.pendulum_mass, p.arm_length, p.pendulum_length / 2, 0, 0, 0, p.gravity};
  env.pendulum_inertia(model.Ixx, model.Iyy, model.Izz);
  // A swing of 0.5 rad with the arm turning at 1 rad/s: the coupling terms all act.
  std::array<double, 4> x{0.3, 0.5, 1.0, 0.0};
  env.reset_to(x[0], x[1], x[2], x[3]);
  const double e0 = env.energy();
  double worst = 0, worst_e = 0;
  for (int k = 0; k < 100; ++k) {  // 1 s
    env.step(act(0));
    for (int i = 0; i < 500; ++i) x = model.rk4(x, Furuta::dt / 500);
    worst = std::max(
        {worst, std::abs(ode_support::wrap(env.theta() - x[0])), std::abs(ode_support::wrap(env.alpha() - x[1]))});
    worst_e = std::max(worst_e, std::abs(env.energy() - e0));
  }
  INFO("worst angle error " << worst << " rad, worst energy change " << worst_e << " J of " << e0);
  // First order in the 1 ms step: the notes measured 3e-3 rad over 1 s for this kind of swing.
  CHECK(worst < 1e-2);
  CHECK(worst_e < 0.02 * std::abs(e0 - (-p.pendulum_mass * p.gravity * p.pendulum_length / 2)) + 1e-9);
}

TEST_CASE("Furuta: with the arm held, the pendulum swings with the physical pendulum's period", "[furuta]") {
  Params p;
  p.pendulum_damping = 0;
  Furuta env(Task::sparse_back, p);
  double ixx, iyy, izz;
  env.pendulum_inertia(ixx, iyy, izz);
  const double lc = p.pendulum_length / 2, Jp = ixx + p.pendulum_mass * lc * lc;
  const double period = 2 * std::numbers::pi * std::sqrt(Jp / (p.pendulum_mass * p.gravity * lc));  // ~0.59 s
  env.reset_to(0, 0.05, 0, 0);
  std::vector<double> crossings;
  double prev = env.alpha();
  for (int k = 1; k <= 400; ++k) {
    env.step(act(0));  // the servo holds the arm at rest
    const double a = env.alpha();
    if (prev < 0 && a >= 0) crossings.push_back((k - 1 + prev / (prev - a)) * Furuta::dt);
    prev = a;
  }
  REQUIRE(crossings.size() >= 4);
  const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  INFO("measured " << measured << " s, analytic " << period << " s, arm moved to " << env.theta());
  CHECK(std::abs(measured - period) / period < 0.01);
  CHECK(std::abs(env.theta()) < 1e-3);
}

TEST_CASE("Furuta: the velocity servo tracks its set-point within the torque limit", "[furuta]") {
  Furuta env;
  env.reset_to(0, 0, 0, 0);
  for (int k = 0; k < 30; ++k) env.step(act(0.5));  // 0.3 s at 10 rad/s
  CHECK_THAT(env.theta_rate(), tol::near(0.5 * env.params().max_speed, 0.02));
  // A set-point outside [-1, 1] is clipped, not extrapolated.
  for (int k = 0; k < 50; ++k) env.step(act(7.0));
  CHECK_THAT(env.theta_rate(), tol::near(env.params().max_speed, 0.02));
}

TEST_CASE("Furuta: the tasks' rewards, termination and observation", "[furuta]") {
  Furuta back(Task::sparse_back), front(Task::sparse_front), shaped(Task::shaped);
  constexpr double pi = std::numbers::pi, deg = pi / 180;
  back.reset_to(pi, pi, 0, 0);
  front.reset_to(pi, pi, 0, 0);
  shaped.reset_to(pi, pi, 0, 0);
  CHECK(back.reward() == 1.0);
  CHECK(front.reward() == 0.0);
  CHECK_THAT(shaped.reward(), tol::near(1.0));
  back.reset_to(pi + 14 * deg, pi - 4 * deg, 0, 0);
  CHECK(back.reward() == 1.0);
  back.reset_to(pi + 16 * deg, pi, 0, 0);
  CHECK(back.reward() == 0.0);
  back.reset_to(pi, pi + 6 * deg, 0, 0);
  CHECK(back.reward() == 0.0);
  front.reset_to(-10 * deg, -pi + 2 * deg, 0, 0);
  CHECK(front.reward() == 1.0);
  // Shaped: r_pos = 0.05 at |1 - cos beta| = 0.1, times the velocity and action factors.
  const double beta = std::acos(0.9);
  shaped.reset_to(0, pi + beta, 0, 0);
  CHECK_THAT(shaped.reward(), tol::near(0.05, 1e-6));
  shaped.reset_to(0, pi, 3, 4);
  CHECK_THAT(shaped.reward(), tol::near(std::exp(-0.05 * 5), 1e-6));

  // A pendulum faster than 30 rad/s ends the episode as a true terminal.
  Furuta fast(Task::shaped);
  fast.reset_to(0, 0, 0, 40);
  const hympo::TimeStep ts = fast.step(act(0));
  CHECK(ts.type == hympo::StepType::last);
  CHECK(ts.discount == 0.0);
  // Otherwise 1000 steps, cut with discount 1.
  Furuta env;
  hympo::Rng rng(3);
  hympo::TimeStep t = env.reset(rng);
  REQUIRE(t.observation.size() == 6);
  CHECK_THAT(t.observation(1), tol::near(1.0, tol::approx_rel, 1e-3));  // cos theta: the arm points to the front
  CHECK_THAT(t.observation(3), tol::near(1.0, tol::approx_rel, 1e-3));  // cos alpha: the pendulum hangs
  int steps = 0;
  while (t.type != hympo::StepType::last) {
    t = env.step(act(0));
    ++steps;
  }
  CHECK(steps == 1000);
  CHECK(t.discount == 1.0);
}

TEST_CASE("Furuta: an energy-pumping law swings the pendulum up within an episode", "[furuta]") {
  // Not a learned policy: it shows that the servo's speed and torque limits make the sparse
  // tasks feasible in 1000 steps (the set-point pushes the arm with the pendulum's swing).
  Furuta env(Task::sparse_front);
  env.reset_to(0, 0.05, 0, 0);
  double closest = 10;
  int first = -1;
  for (int k = 0; k < 1000 && first < 0; ++k) {
    const double s = env.alpha_rate() * std::cos(env.alpha());
    const hympo::TimeStep ts = env.step(act(s > 0 ? -1.0 : 1.0));
    closest = std::min(closest, std::abs(env.beta()));
    if (std::abs(env.beta()) < 5 * std::numbers::pi / 180) first = k;
    if (ts.type == hympo::StepType::last) break;
  }
  INFO("closest approach to upright " << closest << " rad");
  CHECK(first >= 0);
}

TEST_CASE("Furuta: an ODE error becomes an exception, and the environment rebuilds its world", "[furuta]") {
  // ODE's own assertion (a body given a negative mass) throws instead of aborting.
  {
    ode_support::World w;
    const dWorldID id = w.create();
    dBodyID b = dBodyCreate(id);
    dMass m;
    dMassSetZero(&m);
    m.mass = -1;
    CHECK_THROWS_AS(dBodySetMass(b, &m), ode_support::OdeError);
    w.poison();
  }
  // A diverging state (NaN) ends the step with a clear error; reset() rebuilds and runs.
  Furuta env;
  hympo::Rng rng(1);
  env.reset(rng);
  env.step(act(0.2));
  env.corrupt_for_test();
  CHECK_THROWS_AS(env.step(act(0.2)), hympo::EnvironmentError);
  CHECK_THROWS_AS(env.step(act(0.2)), hympo::EnvironmentError);  // the poisoned world is not stepped
  env.reset(rng);
  const hympo::TimeStep ts = env.step(act(0.2));
  CHECK(ts.observation.allFinite());
  CHECK(ts.type == hympo::StepType::mid);
}

TEST_CASE("Furuta: the same seed gives the same episode, also with worlds stepped in parallel threads", "[furuta]") {
  auto episode = [](std::uint64_t seed) {
    Furuta env(Task::shaped);
    hympo::Rng rng(seed);
    env.reset(rng);
    hympo::VectorX sum = hympo::VectorX::Zero(6);
    for (int k = 0; k < 300; ++k) sum += env.step(act(std::sin(0.05 * k + static_cast<double>(seed)))).observation;
    return sum;
  };
  const hympo::VectorX a = episode(1), b = episode(2);
  CHECK(episode(1) == a);
  CHECK(a != b);
  ode_support::init();  // before threads
  hympo::VectorX pa, pb;
  // Each thread that steps a world gets ODE's per-thread data (allocated once, on the thread
  // that initialised ODE, before); a thread that never touches ODE does not.
  bool ready_a = false, ready_b = false, ready_idle = true;
  std::thread t1([&] {
    pa = episode(1);
    ready_a = ode_support::thread_data_ready();
  });
  std::thread t2([&] {
    pb = episode(2);
    ready_b = ode_support::thread_data_ready();
  });
  std::thread t3([&] { ready_idle = ode_support::thread_data_ready(); });
  t1.join();
  t2.join();
  t3.join();
  CHECK(pa == a);
  CHECK(pb == b);
  CHECK(ready_a);
  CHECK(ready_b);
  CHECK_FALSE(ready_idle);
}
