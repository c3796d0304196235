// SPDX-License-Identifier: Apache-2.0
// Retrace targets against a brute-force reference: the explicit sum over j of products of
// discounts and traces (Munos et al. 2016 / Hybrid MPO appendix, with per-step discounts),
//   G_t = Q_t + sum_{j=t}^{T-1} (prod_{k=t}^{j-1} gamma d_k)(prod_{k=t+1}^{j} c_k) [r_j + gamma d_j V_{j+1} - Q_j].
#include <catch2/catch.hpp>

#include <hympo/core/rng.hpp>
#include <hympo/mpo/retrace.hpp>

#include <algorithm>
#include <cmath>
#include "tolerance.hpp"

using namespace hympo;
using Row = RowVectorXT<double>;

namespace {
double brute_force(Index B, Index T, Index b, Index t, const Row& q, const Row& v, const Row& r, const Row& d,
                   const Row& lp, const Row& lb, double gamma, double lambda) {
  auto at = [&](Index tt) { return tt * B + b; };
  double g = q(at(t));
  for (Index j = t; j < T; ++j) {
    double disc = 1, trace = 1;
    for (Index k = t; k < j; ++k) disc *= gamma * d(at(k));
    for (Index k = t + 1; k <= j; ++k) trace *= lambda * std::min(1.0, std::exp(lp(at(k)) - lb(at(k))));
    g += disc * trace * (r(at(j)) + gamma * d(at(j)) * v(at(j)) - q(at(j)));
  }
  return g;
}
}  // namespace

TEST_CASE("Retrace recursion equals the explicit sum of trace products", "[retrace]") {
  Rng rng(GENERATE(1, 2, 3));
  const double lambda = GENERATE(1.0, 0.95, 0.3);
  const Index B = 7, T = 6;
  Row q(B * T), v(B * T), r(B * T), d(B * T), lp(B * T), lb(B * T);
  for (Index c = 0; c < B * T; ++c) {
    q(c) = rng.normal() * 3;
    v(c) = rng.normal() * 3;
    r(c) = rng.normal();
    d(c) = 1.0;
    lp(c) = rng.normal();
    lb(c) = lp(c) + rng.normal() * 1.5;  // ratios on both sides of 1: some traces truncated
  }
  // Sequence 0 ends in a true terminal at its last step; sequence 1 at step 2 is not possible
  // inside a sequence (replay never crosses episodes), but d = 0 mid-sequence must still cut.
  d((T - 1) * B + 0) = 0.0;
  d(2 * B + 1) = 0.0;
  // Sequence 2: a time-limit cut at the end keeps d = 1 and bootstraps from V(s_T).
  Row out;
  retrace_targets(B, T, q, v, r, d, lp, lb, 0.99, lambda, out);
  for (Index b = 0; b < B; ++b)
    for (Index t = 0; t < T; ++t) {
      const double ref = brute_force(B, T, b, t, q, v, r, d, lp, lb, 0.99, lambda);
      CHECK_THAT(out(t * B + b), tol::near(ref, 1e-12, 1e-12));
    }
  // A terminal at the last step: the target is the reward alone.
  CHECK_THAT(out((T - 1) * B + 0), tol::near(r((T - 1) * B + 0)));
}

TEST_CASE("Retrace with all traces zero is the one-step expected-SARSA target", "[retrace]") {
  const Index B = 3, T = 4;
  Rng rng(9);
  Row q(B * T), v(B * T), r(B * T), d = Row::Ones(B * T), lp(B * T), lb(B * T);
  for (Index c = 0; c < B * T; ++c) {
    q(c) = rng.normal();
    v(c) = rng.normal();
    r(c) = rng.normal();
    lp(c) = 0;
    lb(c) = 0;
  }
  Row out;
  retrace_targets(B, T, q, v, r, d, lp, lb, 0.9, 0.0, out);
  for (Index c = 0; c < B * T; ++c) CHECK_THAT(out(c), tol::near(r(c) + 0.9 * v(c)));
}

TEST_CASE("Retrace rejects mismatched sizes", "[retrace]") {
  Row a = Row::Zero(6), bad = Row::Zero(5), out;
  CHECK_THROWS_AS(retrace_targets(2, 3, bad, a, a, a, a, a, 0.9, 1.0, out), DimensionError);
}

TEST_CASE("Retrace with padding equals the brute-force sum over the real steps only", "[retrace]") {
  // A sequence that ends after `real` steps, padded to T: its targets must be those of the
  // shorter sequence, whatever the padded columns hold.
  Rng rng(GENERATE(4, 5));
  const Index B = 5, T = 6;
  Row q(B * T), v(B * T), r(B * T), d(B * T), lp(B * T), lb(B * T), mask(B * T);
  for (Index c = 0; c < B * T; ++c) {
    q(c) = rng.normal() * 3;
    v(c) = rng.normal() * 3;
    r(c) = rng.normal();
    d(c) = 1.0;
    lp(c) = rng.normal();
    lb(c) = lp(c) + rng.normal();
    mask(c) = 1.0;
  }
  const Index real[B] = {6, 1, 3, 5, 2};
  for (Index b = 0; b < B; ++b)
    for (Index t = real[b]; t < T; ++t) {
      mask(t * B + b) = 0.0;
      q(t * B + b) = 1e6 * rng.normal();  // garbage
      r(t * B + b) = 1e6 * rng.normal();
      v(t * B + b) = 1e6 * rng.normal();
      lp(t * B + b) = 50.0;  // a large ratio: an uncut trace would carry the garbage
    }
  d((real[2] - 1) * B + 2) = 0.0;  // sequence 2 ends in a terminal, the others in a time limit
  Row out;
  retrace_targets(B, T, q, v, r, d, lp, lb, mask, 0.99, 1.0, out);
  for (Index b = 0; b < B; ++b)
    for (Index t = 0; t < T; ++t) {
      const double ref = t < real[b] ? brute_force(B, real[b], b, t, q, v, r, d, lp, lb, 0.99, 1.0) : 0.0;
      CHECK_THAT(out(t * B + b), tol::near(ref, 1e-12, 1e-12));
    }
}
