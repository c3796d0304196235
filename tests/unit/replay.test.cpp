// SPDX-License-Identifier: Apache-2.0
// Sequence replay: sequences never cross an episode start and are padded past an episode's end
// (mask 0), every stored transition starts a sequence and sampling is uniform over them,
// terminals and short episodes included (chi-square), eviction keeps the count of valid
// sequences exact against an independent model of the ring, storage is one slot per
// observation; the samples-per-insert limiter holds its ratio.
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
}  // namespace

TEST_CASE("Sequences stay inside one episode, padded past its end", "[replay]") {
  SequenceReplay<Space> r(2, 1000, 4);
  fill(r, {3, 10, 4, 7, 1});  // every transition starts a sequence, the 3- and 1-step episodes too
  CHECK(r.sequences() == 3 + 10 + 4 + 7 + 1);
  const std::vector<int> lengths = {3, 10, 4, 7, 1};
  Rng rng(5);
  SequenceBatch<Space> b;
  const Index B = 2000;
  r.sample(rng, B, b);
  int padded = 0, short_episode = 0, one_step = 0;
  for (Index i = 0; i < B; ++i) {
    const float ep = b.observations(0, i), t0 = b.observations(1, i);
    const int len = lengths[static_cast<std::size_t>(ep)];
    REQUIRE(t0 < static_cast<float>(len));  // a start holds a transition
    const int real = std::min(4, len - static_cast<int>(t0));
    short_episode += ep == 0.0f;
    one_step += ep == 4.0f;
    for (Index t = 0; t <= 4; ++t) {
      CHECK(b.observations(0, t * B + i) == ep);  // same episode throughout
      // The real observations advance; padding repeats the episode's last one.
      CHECK(b.observations(1, t * B + i) == t0 + static_cast<float>(std::min<Index>(t, real)));
    }
    for (Index t = 0; t < 4; ++t) {
      const Index c = t * B + i;
      if (t < real) {
        CHECK(b.mask(c) == 1.0f);
        CHECK(b.actions.continuous(0, c) == t0 + static_cast<float>(t));
        CHECK(b.rewards(c) == t0 + static_cast<float>(t));
        CHECK(b.discounts(c) == (t0 + static_cast<float>(t) + 1 == static_cast<float>(len) ? 0.0f : 1.0f));
        CHECK_THAT(b.behaviour_log_probs(c), tol::near(-0.5 * (t0 + t)));
      } else {
        ++padded;
        CHECK(b.mask(c) == 0.0f);
        CHECK(b.rewards(c) == 0.0f);
        CHECK(b.discounts(c) == 0.0f);
        CHECK(b.actions.continuous(0, c) == t0 + static_cast<float>(real - 1));  // the last real action
      }
    }
  }
  CHECK(padded > 0);
  CHECK(short_episode > 0);  // shorter than T, sampled
  CHECK(one_step > 0);
  CHECK(b.real_transitions() == B * 4 - padded);
}

TEST_CASE("Sampling is uniform over every stored transition, terminals included (chi-square)", "[replay]") {
  SequenceReplay<Space> r(2, 1000, 3);
  fill(r, {12, 8, 20, 2});  // 42 transitions, 4 of them terminal; one episode of length 2
  REQUIRE(r.sequences() == 42);
  Rng rng(11);
  SequenceBatch<Space> b;
  std::map<std::pair<int, int>, int> counts;
  const int draws = 42 * 400;
  for (int k = 0; k < draws / 200; ++k) {
    r.sample(rng, 200, b);
    for (Index i = 0; i < 200; ++i)
      ++counts[{static_cast<int>(b.observations(0, i)), static_cast<int>(b.observations(1, i))}];
  }
  REQUIRE(counts.size() == 42);
  CHECK(counts.count({0, 11}) == 1);  // the terminal transition of episode 0
  CHECK(counts.count({3, 0}) == 1);   // the length-2 episode
  CHECK(counts.count({3, 1}) == 1);
  double chi2 = 0;
  for (const auto& [k, c] : counts) chi2 += (c - 400.0) * (c - 400.0) / 400.0;
  // 41 degrees of freedom: the 99.9% quantile is 74.7; a sampler that favours interior
  // transitions (T times less often at terminals) lands far above.
  CHECK(chi2 < 74.7);
}

TEST_CASE("A start in the open episode waits for its T transitions or the episode's end", "[replay]") {
  SequenceReplay<Space> r(2, 100, 4);
  VectorX o = VectorX::Zero(2);
  r.begin_episode(o);
  Action<Space> a;
  for (int t = 0; t < 6; ++t) r.add(a, 0.0, 1.0, 0.0, o);
  CHECK(r.sequences() == 3);  // starts 0..2 have their 4 transitions stored; 3..5 wait
  r.end_episode();
  CHECK(r.sequences() == 6);
  r.end_episode();  // a second call changes nothing
  CHECK(r.sequences() == 6);
}

TEST_CASE("Eviction in the ring keeps the valid-sequence count exact", "[replay]") {
  // An independent model of the ring: the episode of every stored slot, oldest first.
  const Index cap = 37, T = 3;
  SequenceReplay<Space> r(2, cap, T);
  Rng rng(3);
  std::vector<int> slots;  // episode ids
  auto model_count = [&](bool open) {
    std::int64_t n = 0;
    const auto size = static_cast<std::int64_t>(slots.size());
    for (std::int64_t g = 0; g + 1 < size; ++g) {
      if (slots[static_cast<std::size_t>(g)] != slots[static_cast<std::size_t>(g + 1)]) continue;
      const bool in_open = open && slots[static_cast<std::size_t>(g)] == slots.back();
      n += (!in_open || g + T < size) ? 1 : 0;
    }
    return n;
  };
  auto push = [&](int ep) {
    slots.push_back(ep);
    if (static_cast<Index>(slots.size()) > cap) slots.erase(slots.begin());
  };
  for (int e = 0; e < 30; ++e) {
    const int len = 1 + static_cast<int>(rng.uniform_int(9));
    VectorX o = VectorX::Zero(2);
    r.begin_episode(o);
    push(e);
    for (int t = 0; t < len; ++t) {
      r.add(Action<Space>{}, 0.0, 1.0, 0.0, o);
      push(e);
      CHECK(r.sequences() == model_count(true));
    }
    r.end_episode();
    CHECK(r.sequences() == model_count(false));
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
