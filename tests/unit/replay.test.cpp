// SPDX-License-Identifier: Apache-2.0
// Sequence replay: sequences never cross an episode start, sampling is uniform over the valid
// starts (chi-square), eviction keeps the count of valid sequences exact, storage is one slot
// per observation; the samples-per-insert limiter holds its ratio.
#include <catch2/catch.hpp>

#include <hympo/replay/replay.hpp>
#include <hympo/spaces/spaces.hpp>

#include <cmath>
#include <map>
#include <vector>
#include "tolerance.hpp"

using namespace hympo;
using Space = HybridSpace<Continuous<1>, Categorical<3>>;

namespace {
// Observation = (episode id, step in episode); the action encodes the step too.
void fill(SequenceReplay<Space>& r, const std::vector<int>& lengths) {
  int ep = 0;
  for (int len : lengths) {
    VectorX o(2);
    o << static_cast<float>(ep), 0.0f;
    r.begin_episode(o);
    for (int t = 0; t < len; ++t) {
      Action<Space> a;
      a.continuous(0) = static_cast<float>(t);
      a.discrete[0] = t % 3;
      o << static_cast<float>(ep), static_cast<float>(t + 1);
      r.add(a, /*reward=*/t, /*discount=*/t + 1 == len ? 0.0 : 1.0, /*log_prob=*/-0.5 * t, o);
    }
    r.end_episode();
    ++ep;
  }
}
std::int64_t brute_valid(const SequenceReplay<Space>& r, std::int64_t head) {
  std::int64_t n = 0;
  for (std::int64_t g = head - r.size(); g < head; ++g) n += r.valid_start(g);
  return n;
}
}  // namespace

TEST_CASE("Sequences stay inside one episode and carry the right transitions", "[replay]") {
  SequenceReplay<Space> r(2, 1000, 4);
  fill(r, {3, 10, 4, 7});  // the 3-step episode holds no complete sequence of 4
  CHECK(r.sequences() == (0 + 7 + 1 + 4));
  Rng rng(5);
  SequenceBatch<Space> b;
  r.sample(rng, 500, b);
  for (Index i = 0; i < 500; ++i) {
    const float ep = b.observations(0, i), t0 = b.observations(1, i);
    for (Index t = 0; t <= 4; ++t) {
      CHECK(b.observations(0, t * 500 + i) == ep);  // same episode throughout
      CHECK(b.observations(1, t * 500 + i) == t0 + static_cast<float>(t));
    }
    for (Index t = 0; t < 4; ++t) {
      CHECK(b.actions.continuous(0, t * 500 + i) == t0 + static_cast<float>(t));
      CHECK(b.rewards(t * 500 + i) == t0 + static_cast<float>(t));
      CHECK_THAT(b.behaviour_log_probs(t * 500 + i), tol::near(-0.5 * (t0 + t)));
    }
    CHECK(ep != 0.0f);  // the short episode is never sampled
  }
}

TEST_CASE("Sampling is uniform over the valid starts (chi-square)", "[replay]") {
  SequenceReplay<Space> r(2, 1000, 3);
  fill(r, {12, 8, 20});  // 10 + 6 + 18 = 34 valid starts
  REQUIRE(r.sequences() == 34);
  Rng rng(11);
  SequenceBatch<Space> b;
  std::map<std::pair<int, int>, int> counts;
  const int draws = 34 * 400;
  for (int k = 0; k < draws / 200; ++k) {
    r.sample(rng, 200, b);
    for (Index i = 0; i < 200; ++i)
      ++counts[{static_cast<int>(b.observations(0, i)), static_cast<int>(b.observations(1, i))}];
  }
  REQUIRE(counts.size() == 34);
  double chi2 = 0;
  for (const auto& [k, c] : counts) chi2 += (c - 400.0) * (c - 400.0) / 400.0;
  // 33 degrees of freedom: the 99.9% quantile is 63.9; a biased sampler lands far above.
  CHECK(chi2 < 63.9);
}

TEST_CASE("Eviction in the ring keeps the valid-sequence count exact", "[replay]") {
  SequenceReplay<Space> r(2, 37, 3);
  Rng rng(3);
  std::vector<int> lengths;
  std::int64_t head = 0;
  for (int e = 0; e < 30; ++e) {
    const int len = 1 + static_cast<int>(rng.uniform_int(9));
    fill(r, {len});
    head += len + 1;
    CHECK(r.sequences() == brute_valid(r, head));
  }
  CHECK(r.size() == 37);
}

TEST_CASE("Storage is flat and per observation slot", "[replay]") {
  // 2,000,000 transitions with a 40-float observation (the paper's replay) fit in 1 GiB.
  const double bytes =
      static_cast<double>(SequenceReplay<HybridSpace<Continuous<4>, Categorical<2>>>::bytes_per_slot(40));
  CHECK(bytes * 2e6 < 1024.0 * 1024 * 1024);
  CHECK_THROWS_AS(SequenceReplay<Space>(2, 3, 3), ConfigError);
  SequenceReplay<Space> r(2, 10, 2);
  Rng rng(1);
  SequenceBatch<Space> b;
  CHECK_THROWS_AS(r.sample(rng, 1, b), Error);
  CHECK_THROWS_AS(r.begin_episode(VectorX::Zero(3)), DimensionError);
}

TEST_CASE("The rate limiter holds the samples-per-insert ratio", "[replay][limiter]") {
  RateLimiter lim(8.0, 100);
  std::int64_t steps = 0;
  for (int i = 0; i < 10000; ++i) {
    lim.inserted();
    while (lim.can_sample(32)) {
      lim.sampled(32);
      ++steps;
    }
    if (lim.inserts() >= 100) CHECK(lim.ratio() <= 8.0);
  }
  CHECK_THAT(lim.ratio(), tol::near(8.0, 0.01));
  CHECK(steps == 10000 * 8 / 32);
  RateLimiter none(0.0, 10);
  for (int i = 0; i < 9; ++i) none.inserted();
  CHECK_FALSE(none.can_sample(1));
  none.inserted();
  CHECK(none.can_sample(1000000));
  CHECK_THROWS_AS(RateLimiter(-1.0, 0), ConfigError);
}
