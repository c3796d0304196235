// SPDX-License-Identifier: Apache-2.0
// The gearbox task (tasks/classic/gearbox.hpp): each gear's valid speeds are those of the
// closed form (1000-6500 rpm through the ratios, first gear from a standstill), the masks say
// so at every step, the drag and rolling resistance decelerate a coasting car as their closed
// form says, the unmasked car charges and disengages an invalid gear, and the hand-written
// driver follows the target far better than a car left in one gear.
#include <catch2/catch.hpp>

#include <tasks/classic/gearbox.hpp>

#include <cmath>
#include <numbers>

using gearbox::Car;
using gearbox::Gearbox;

namespace {
/// Speed (m/s) at engine speed rpm in gear g, from the ratios.
double speed_at(int g, double rpm) {
  return rpm * 2.0 * std::numbers::pi / 60.0 * Car::wheel /
         (Car::ratio[static_cast<std::size_t>(g)] * Car::final_drive);
}
}  // namespace

TEST_CASE("Each gear is valid between its stall and its rev limit, first gear from a standstill", "[gearbox]") {
  for (int g = 0; g < Car::gears; ++g) {
    const double lo = g == 0 ? 0.0 : speed_at(g, Car::stall_rpm), hi = speed_at(g, Car::max_rpm);
    INFO("gear " << g + 1 << ": " << lo << " to " << hi << " m/s");
    CHECK(Car::valid(g, lo + 1e-6));
    CHECK(Car::valid(g, hi - 1e-6));
    CHECK_FALSE(Car::valid(g, hi + 1e-3));
    if (g > 0) CHECK_FALSE(Car::valid(g, lo - 1e-3));
  }
  // First gear's top speed is 14.6 m/s; fifth engages from 9.8 m/s.
  CHECK(speed_at(0, Car::max_rpm) == Approx(14.58).epsilon(1e-3));
  CHECK(speed_at(4, Car::stall_rpm) == Approx(9.82).epsilon(1e-3));
}

TEST_CASE("The time steps' masks are the valid gears at the speed, in every step", "[gearbox]") {
  Gearbox env;
  hympo::Rng rng(3);
  hympo::TimeStep ts = env.reset(rng);
  int steps = 0;
  while (!ts.last()) {
    REQUIRE(ts.action_mask.size() == Car::gears);
    for (int g = 0; g < Car::gears; ++g) REQUIRE((ts.action_mask(g) != 0) == Car::valid(g, env.v));
    ts = env.step(gearbox::scripted(env));
    ++steps;
  }
  CHECK(steps == Gearbox::episode_steps);
  CHECK(env.invalid_gears == 0);
  Gearbox plain;
  plain.masked = false;
  CHECK(plain.reset(rng).action_mask.size() == 0);
}

TEST_CASE("Coasting decelerates by drag and rolling resistance, and an invalid gear drives nothing", "[gearbox]") {
  double v = 20.0;
  Car::step(v, 0.0, 3, true);
  CHECK(v == Approx(20.0 - Car::dt * (Car::drag * 400.0 + Car::rolling) / Car::mass).epsilon(1e-12));
  Gearbox env;
  env.masked = false;
  hympo::Rng rng(1);
  env.reset(rng);
  env.target = 20.0;
  hympo::Action<Gearbox::action_space> a;
  a.continuous(0) = 1.0f;
  a.discrete[0] = 4;  // fifth gear at a standstill: stalls
  const hympo::TimeStep ts = env.step(a);
  CHECK(env.invalid_gears == 1);
  CHECK(env.v == 0.0);
  CHECK(ts.reward == Approx(-2.0 - 0.5));
}

TEST_CASE("The hand-written driver follows the target far better than one gear held", "[gearbox]") {
  auto mean_return = [](int held) {
    Gearbox env;
    env.masked = false;
    hympo::Rng rng(7);
    double total = 0;
    for (int e = 0; e < 10; ++e) {
      hympo::TimeStep ts = env.reset(rng);
      while (!ts.last()) {
        auto a = gearbox::scripted(env);
        if (held >= 0) a.discrete[0] = held;
        ts = env.step(a);
        total += ts.reward;
      }
    }
    return total / 10;
  };
  const double driver = mean_return(-1);
  INFO("driver " << driver << ", first gear held " << mean_return(0) << ", third " << mean_return(2));
  CHECK(driver > mean_return(0) + 50);
  CHECK(driver > mean_return(2) + 50);
}
