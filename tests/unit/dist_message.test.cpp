// SPDX-License-Identifier: Apache-2.0
// The messages of distributed training (dist/message.hpp), without MPI: a chunk and a
// parameter snapshot survive encoding exactly, and every kind of bad message (a flipped byte,
// a truncation, another action space, another observation size, a non-finite value, a
// discrete action out of range, a discount outside [0, 1], a forged count) is refused with a
// CheckpointError that says what is wrong.
#include <catch2/catch.hpp>

#include <hympo/dist/message.hpp>
#include <hympo/networks/policy_network.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace hympo;
using Space = HybridSpace<Continuous<2>, Categorical<3>>;
using Other = HybridSpace<Continuous<2>, Categorical<4>>;
using Catch::Matchers::Contains;

namespace {
constexpr Index kObs = 4;

dist::Chunk<Space> make_chunk(int n, bool starts = true) {
  dist::Chunk<Space> c;
  c.rank = 3;
  c.sequence = 7;
  c.policy_version = 120;
  c.starts_episode = starts;
  c.end = dist::ChunkEnd::finished;
  c.episode_return = -12.5;
  c.episode_length = 40;
  if (starts) c.first_observation = VectorX::LinSpaced(kObs, -1.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    Action<Space> a;
    a.continuous << 0.25f * static_cast<float>(i), -0.5f;
    a.discrete[0] = i % 3;
    VectorX o = VectorX::Constant(kObs, 0.1f * static_cast<float>(i));
    c.add(a, -1.0 * i, i == n - 1 ? 0.0 : 1.0, -0.75 - i, o);
  }
  return c;
}

std::string what_of(const std::string& bytes, Index obs = kObs) {
  try {
    dist::decode_chunk<Space>(bytes, obs, "chunk from rank 3");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a chunk survives encoding exactly") {
  const auto c = make_chunk(25);
  const auto d = dist::decode_chunk<Space>(dist::encode(c, kObs), kObs, "test");
  CHECK(d.rank == 3);
  CHECK(d.sequence == 7);
  CHECK(d.policy_version == 120);
  CHECK(d.starts_episode);
  CHECK(d.end == dist::ChunkEnd::finished);
  CHECK(d.episode_return == -12.5);
  CHECK(d.episode_length == 40);
  REQUIRE(d.size() == 25);
  CHECK(d.first_observation == c.first_observation);
  for (std::int64_t i = 0; i < 25; ++i) {
    const auto k = static_cast<std::size_t>(i);
    CHECK(d.actions[k].continuous == c.actions[k].continuous);
    CHECK(d.actions[k].discrete == c.actions[k].discrete);
    CHECK(d.rewards[k] == c.rewards[k]);
    CHECK(d.discounts[k] == c.discounts[k]);
    CHECK(d.log_probs[k] == c.log_probs[k]);
    CHECK(d.next_observation(i) == c.next_observation(i));
  }
  // An empty continuation chunk (an episode's end after a full chunk) too.
  dist::Chunk<Space> e;
  e.end = dist::ChunkEnd::abandoned;
  const auto de = dist::decode_chunk<Space>(dist::encode(e, kObs), kObs, "test");
  CHECK(de.size() == 0);
  CHECK_FALSE(de.starts_episode);
  CHECK(de.end == dist::ChunkEnd::abandoned);
}

TEST_CASE("clear() starts a new chunk and add() grows it past its first storage") {
  auto c = make_chunk(40);
  c.clear();
  CHECK(c.size() == 0);
  Action<Space> a;
  a.continuous << 1, 2;
  a.discrete[0] = 2;
  for (int i = 0; i < 3; ++i) c.add(a, 1.0, 1.0, 0.0, VectorX::Constant(kObs, static_cast<float>(i)));
  CHECK(c.size() == 3);
  CHECK(c.next_observation(2)(0) == 2.0f);
}

TEST_CASE("every flipped byte of a chunk is detected") {
  // Every byte but the header's 4 reserved ones (offsets 20-23, core/file.hpp), which no
  // reader interprets: the header fields are each checked, the payload by its checksum.
  const std::string good = dist::encode(make_chunk(5), kObs);
  int refused = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    refused += what_of(bad).empty() ? 0 : 1;
  }
  CHECK(refused == static_cast<int>(good.size()) - 4);
  CHECK_THAT(what_of(good.substr(0, good.size() - 3)), Contains("truncated"));
}

TEST_CASE("a chunk for another action space or observation size is refused, naming both") {
  dist::Chunk<Other> o;
  o.end = dist::ChunkEnd::open;
  const std::string msg = what_of(dist::encode(o, kObs));
  CHECK_THAT(msg, Contains("c2;d4") && Contains("c2;d3"));
  CHECK_THAT(what_of(dist::encode(make_chunk(2), kObs), kObs + 1), Contains("4-dimensional observations"));
}

TEST_CASE("a chunk with an impossible value is refused, naming it") {
  auto c = make_chunk(3);
  c.next_observations(1, 1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THAT(what_of(dist::encode(c, kObs)), Contains("non-finite observation"));
  c = make_chunk(3);
  c.actions[2].discrete[0] = 3;
  CHECK_THAT(what_of(dist::encode(c, kObs)), Contains("discrete action 3 in dimension 0, which has 3 choices"));
  c = make_chunk(3);
  c.discounts[0] = 1.5;
  CHECK_THAT(what_of(dist::encode(c, kObs)), Contains("discount outside [0, 1]"));
  c = make_chunk(3);
  c.rewards[1] = std::numeric_limits<double>::infinity();
  CHECK_THAT(what_of(dist::encode(c, kObs)), Contains("non-finite reward"));
  c = make_chunk(3);
  c.actions[0].continuous(1) = std::numeric_limits<float>::infinity();
  CHECK_THAT(what_of(dist::encode(c, kObs)), Contains("non-finite continuous action"));
}

TEST_CASE("a chunk that declares more transitions than it holds is refused before allocating") {
  // A forged count with a valid checksum: the reader checks it against the bytes left.
  io::Writer w;
  w.str(space_signature<Space>());
  w.put<std::int64_t>(kObs);
  w.put<std::int32_t>(1);
  w.put<std::int64_t>(0);
  w.put<std::int64_t>(0);
  w.put<std::uint8_t>(0);
  w.put<std::uint8_t>(0);
  w.put<double>(0);
  w.put<std::int64_t>(0);
  w.put<std::int64_t>(500000);  // transitions, none of them in the message
  w.put<std::uint8_t>(0);       // no action masks
  CHECK_THAT(what_of(io::seal(io::Kind::chunk, w.data())), Contains("too short for the transitions"));
  // A policy file is not a chunk.
  CHECK_THAT(what_of(io::seal(io::Kind::policy, w.data())), Contains("expected a chunk file"));
}

TEST_CASE("policy parameters survive encoding, with and without the normalizer") {
  PolicyNetwork<Space> policy(kObs, PolicyConfig{{8, 8}});
  Rng rng(5);
  policy.init(rng);
  ObservationNormalizer norm(kObs, 5.0);
  norm.update(VectorX::Constant(kObs, 1.0f));
  norm.update(VectorX::Constant(kObs, 3.0f));
  const auto p = dist::decode_params(dist::encode(42, policy.params(), &norm), policy.params().size(), kObs, "test");
  CHECK(p.version == 42);
  CHECK(p.values == policy.params().value);
  REQUIRE(p.has_normalizer);
  CHECK(p.normalizer == norm);
  const auto q = dist::decode_params(dist::encode(0, policy.params(), nullptr), policy.params().size(), kObs, "test");
  CHECK_FALSE(q.has_normalizer);
  // Another network's parameters, or a flipped byte, are refused.
  try {
    dist::decode_params(dist::encode(1, policy.params(), nullptr), policy.params().size() + 1, kObs, "rank 2");
    FAIL("accepted parameters of another size");
  } catch (const CheckpointError& e) {
    CHECK_THAT(std::string(e.what()), Contains("this actor's policy has"));
  }
  std::string bad = dist::encode(1, policy.params(), nullptr);
  bad[bad.size() / 2] ^= 0x10;
  CHECK_THROWS_AS(dist::decode_params(bad, policy.params().size(), kObs, "rank 2"), CheckpointError);
}
