/// @file message.hpp
/// The messages of distributed training (docs/design.md section 9), with no MPI in sight so that they
/// are tested like any other code: a `Chunk` of consecutive steps of one actor's episode, sent
/// actor -> learner, and a `PolicyParams` snapshot, sent learner -> actors. Both are sealed as
/// checkpoints are (core/file.hpp: magic, kind, format version, size, FNV-1a checksum), and a
/// chunk carries the action space's signature and the observation size: a flipped byte, a
/// message of another hympo version or of an actor running another action space is refused
/// with a CheckpointError that says why, and the learner counts and drops it.
///
/// Chunk payload: signature, observation dims, actor rank, the actor's chunk sequence number,
/// the policy version the actor acted with (the learner steps of its parameters), whether the
/// chunk starts an episode (then the episode's first observation follows), how it ends
/// (open: more chunks of this episode follow; finished: the environment ended the episode;
/// abandoned: the actor stopped or an EpisodeAborted cut it, so it ends at its last good
/// observation and is not counted as an episode), the finished episode's return and length,
/// whether the chunk carries action masks, then n transitions (continuous action, discrete
/// action, reward, discount, behaviour log-prob, next observation, and its mask when masked;
/// the first observation's mask follows it likewise).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hympo/core/file.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/categorical.hpp"
#include "hympo/nn/parameters.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/normalizer.hpp"

namespace hympo::dist {

enum class ChunkEnd : std::uint8_t { open = 0, finished = 1, abandoned = 2 };

template <ActionSpace Space, class S = Scalar>
struct Chunk {
  static constexpr int Dc = Space::continuous_dims;
  static constexpr int Dd = Space::discrete_dims;
  /// The most transitions a chunk may declare (a bound for decoding, far above any sender's).
  static constexpr std::int64_t max_transitions = 1 << 20;

  std::int32_t rank = 0;            ///< the sending actor's rank
  std::int64_t sequence = 0;        ///< 0, 1, 2, ... per actor
  std::int64_t policy_version = 0;  ///< learner steps of the parameters the actor acted with
  bool starts_episode = false;      ///< `first_observation` is the episode's first
  ChunkEnd end = ChunkEnd::open;    ///< how the chunk ends
  double episode_return = 0;        ///< when end == finished: the whole episode's return
  std::int64_t episode_length = 0;  ///< and its length
  VectorXT<S> first_observation;    ///< when starts_episode
  std::vector<Action<Space, S>> actions;
  std::vector<double> rewards, discounts, log_probs;
  MatrixXT<S> next_observations;  ///< obs_dims x n (grown by add())
  /// Action masks (TimeStep::action_mask): `masked` once an observation of the chunk had one;
  /// then `first_mask` (when starts_episode; empty: all valid) and a column of `next_masks`
  /// per transition (logits x n, grown by add()) hold them.
  bool masked = false;
  ChoiceMask first_mask;
  ActionMask next_masks;

  std::int64_t size() const { return static_cast<std::int64_t>(actions.size()); }
  /// Starts a new chunk (keeps the storage).
  void clear() {
    starts_episode = false;
    end = ChunkEnd::open;
    episode_return = 0;
    episode_length = 0;
    actions.clear();
    rewards.clear();
    discounts.clear();
    log_probs.clear();
    masked = false;
    first_mask.resize(0);
    filled = 0;
  }
  /// The episode's first observation (this chunk starts it) and its mask.
  template <class Obs>
  void begin(const Obs& first, const ChoiceMask& mask = {}) {
    starts_episode = true;
    first_observation = first.template cast<S>();
    first_mask = mask;
    if (mask.size() > 0) mark_masked();
  }
  template <class Obs>
  void add(const Action<Space, S>& a, double reward, double discount, double logp, const Obs& next,
           const ChoiceMask& next_mask = {}) {
    if (next_observations.cols() <= filled || next_observations.rows() != next.size())
      next_observations.conservativeResize(next.size(), std::max<Index>(16, 2 * next_observations.cols()));
    if (next_mask.size() > 0) mark_masked();
    if (masked) {
      if (next_masks.cols() < next_observations.cols()) {
        const Index old = next_masks.cols();
        next_masks.conservativeResize(logits, next_observations.cols());
        next_masks.rightCols(next_masks.cols() - old).setOnes();
      }
      if (next_mask.size() > 0)
        next_masks.col(filled) = next_mask;
      else
        next_masks.col(filled).setOnes();
    }
    next_observations.col(filled++) = next.template cast<S>();
    actions.push_back(a);
    rewards.push_back(reward);
    discounts.push_back(discount);
    log_probs.push_back(logp);
  }
  /// Column i of the next observations, and its mask (empty when the chunk has none).
  auto next_observation(std::int64_t i) const { return next_observations.col(static_cast<Index>(i)); }
  auto next_mask(std::int64_t i) const {
    return next_masks.col(static_cast<Index>(i)).head(masked ? next_masks.rows() : 0);
  }

  Index filled = 0;  ///< the columns of next_observations in use
  static constexpr Index logits = Space::logits_dims;

 private:
  // The transitions before the first mask had every choice valid.
  void mark_masked() {
    if (masked) return;
    masked = true;
    next_masks.resize(logits, std::max<Index>(next_observations.cols(), 1));
    next_masks.setOnes();
  }
};

/// The chunk's sealed bytes.
template <ActionSpace Space, class S>
std::string encode(const Chunk<Space, S>& c, Index observation_dims) {
  io::Writer w;
  w.str(space_signature<Space>());
  w.put<std::int64_t>(observation_dims);
  w.put<std::int32_t>(c.rank);
  w.put<std::int64_t>(c.sequence);
  w.put<std::int64_t>(c.policy_version);
  w.put<std::uint8_t>(c.starts_episode ? 1 : 0);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(c.end));
  w.put<double>(c.episode_return);
  w.put<std::int64_t>(c.episode_length);
  w.put<std::int64_t>(c.size());
  w.put<std::uint8_t>(c.masked ? 1 : 0);
  if (c.starts_episode) w.matrix(c.first_observation);
  if (c.starts_episode && c.masked) {
    if (c.first_mask.size() > 0)
      w.matrix(c.first_mask);
    else
      w.matrix(ChoiceMask::Ones(c.logits));
  }
  for (std::int64_t i = 0; i < c.size(); ++i) {
    const auto& a = c.actions[static_cast<std::size_t>(i)];
    if constexpr (Chunk<Space, S>::Dc > 0) w.matrix(a.continuous);
    for (int j = 0; j < Chunk<Space, S>::Dd; ++j) w.put<std::int32_t>(a.discrete[static_cast<std::size_t>(j)]);
    w.put<double>(c.rewards[static_cast<std::size_t>(i)]);
    w.put<double>(c.discounts[static_cast<std::size_t>(i)]);
    w.put<double>(c.log_probs[static_cast<std::size_t>(i)]);
    w.matrix(c.next_observation(i));
    if (c.masked) w.matrix(c.next_masks.col(static_cast<Index>(i)));
  }
  return io::seal(io::Kind::chunk, w.data());
}

/// A chunk from its bytes (`from` names the sender in errors), every value checked: the
/// signature and observation size against this learner's, finite observations, actions,
/// rewards and log-probs, discrete actions within their choices, discounts in [0, 1], the
/// declared count against the bytes. Throws CheckpointError naming what is wrong.
template <ActionSpace Space, class S = Scalar>
Chunk<Space, S> decode_chunk(std::string_view bytes, Index observation_dims, const std::string& from) {
  using C = Chunk<Space, S>;
  io::Reader r(io::unseal(bytes, io::Kind::chunk, from), from);
  const std::string sig = r.str("action space signature", 4096);
  if (sig != space_signature<Space>())
    r.fail("was sent for action space \"" + sig + "\", the learner's is \"" + space_signature<Space>() + "\"");
  const auto od = r.get<std::int64_t>("observation size");
  if (od != observation_dims)
    r.fail("has " + std::to_string(od) + "-dimensional observations, the learner's are " +
           std::to_string(observation_dims) + "-dimensional");
  C c;
  c.rank = r.get<std::int32_t>("rank");
  c.sequence = r.get<std::int64_t>("sequence number");
  c.policy_version = r.get<std::int64_t>("policy version");
  const auto starts = r.get<std::uint8_t>("episode start flag");
  const auto end = r.get<std::uint8_t>("episode end");
  c.episode_return = r.get<double>("episode return");
  c.episode_length = r.get<std::int64_t>("episode length");
  const auto n = r.get<std::int64_t>("transition count");
  const auto masked = r.get<std::uint8_t>("mask flag");
  if (starts > 1 || end > 2 || masked > 1) r.fail("has an invalid episode or mask flag");
  if (c.sequence < 0 || c.policy_version < 0 || c.episode_length < 0) r.fail("has a negative counter");
  if (n < 0 || n > C::max_transitions) r.fail("declares " + std::to_string(n) + " transitions");
  if (!std::isfinite(c.episode_return)) r.fail("has a non-finite episode return");
  c.starts_episode = starts == 1;
  c.end = static_cast<ChunkEnd>(end);
  c.masked = masked == 1;
  const double per =
      sizeof(S) * static_cast<double>(C::Dc + observation_dims) + 4.0 * C::Dd + 24.0 + (c.masked ? C::logits : 0);
  r.need(per * static_cast<double>(n) + (c.starts_episode ? sizeof(S) * static_cast<double>(observation_dims) : 0.0),
         "the transitions");
  if (c.starts_episode) {
    c.first_observation.resize(observation_dims);
    r.matrix(c.first_observation, "first observation");
    if (!c.first_observation.allFinite()) r.fail("holds a non-finite observation");
  }
  // A mask of 0/1 entries with a valid choice in each dimension.
  auto read_mask = [&](auto&& m, const char* field) {
    ChoiceMask v(C::logits);
    r.matrix(v, field);
    if ((v.array() > 1).any()) r.fail(std::string("holds an ") + field + " entry other than 0 or 1");
    if (const int j = categorical::all_masked_dimension(v, 0, Space::choices, logits_offsets<Space>); j >= 0)
      r.fail(std::string("holds an ") + field + " with no valid choice in dimension " + std::to_string(j));
    m = v;
  };
  if (c.starts_episode && c.masked) read_mask(c.first_mask, "action mask");
  if (c.masked) c.next_masks.resize(C::logits, static_cast<Index>(n));
  c.actions.resize(static_cast<std::size_t>(n));
  c.rewards.resize(static_cast<std::size_t>(n));
  c.discounts.resize(static_cast<std::size_t>(n));
  c.log_probs.resize(static_cast<std::size_t>(n));
  c.next_observations.resize(observation_dims, static_cast<Index>(n));
  c.filled = static_cast<Index>(n);
  VectorXT<S> o(observation_dims);
  for (std::int64_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    auto& a = c.actions[k];
    if constexpr (C::Dc > 0) {
      r.matrix(a.continuous, "continuous action");
      if (!a.continuous.allFinite()) r.fail("holds a non-finite continuous action");
    }
    for (int j = 0; j < C::Dd; ++j) {
      const auto d = r.get<std::int32_t>("discrete action");
      if (d < 0 || d >= Space::choices[static_cast<std::size_t>(j)])
        r.fail("holds discrete action " + std::to_string(d) + " in dimension " + std::to_string(j) + ", which has " +
               std::to_string(Space::choices[static_cast<std::size_t>(j)]) + " choices");
      // The mask of the observation the action left (known unless it is in another chunk).
      const Index at = logits_offsets<Space>[static_cast<std::size_t>(j)] + d;
      if (c.masked && ((i > 0 && c.next_masks(at, static_cast<Index>(i - 1)) == 0) ||
                       (i == 0 && c.starts_episode && c.first_mask(at) == 0)))
        r.fail("holds discrete action " + std::to_string(d) + " in dimension " + std::to_string(j) +
               ", which its state's action mask forbids");
      a.discrete[static_cast<std::size_t>(j)] = d;
    }
    c.rewards[k] = r.get<double>("reward");
    c.discounts[k] = r.get<double>("discount");
    c.log_probs[k] = r.get<double>("behaviour log-prob");
    if (!std::isfinite(c.rewards[k]) || !std::isfinite(c.log_probs[k])) r.fail("holds a non-finite reward or log-prob");
    if (!(c.discounts[k] >= 0 && c.discounts[k] <= 1)) r.fail("holds a discount outside [0, 1]");
    r.matrix(o, "next observation");
    if (!o.allFinite()) r.fail("holds a non-finite observation");
    c.next_observations.col(static_cast<Index>(i)) = o;
    if (c.masked) read_mask(c.next_masks.col(static_cast<Index>(i)), "action mask");
  }
  r.expect_end();
  return c;
}

/// The learner's policy as the actors act with it: its version (learner steps), the flat
/// parameters and, when normalising observations, the normaliser's statistics.
struct PolicyParams {
  std::int64_t version = 0;
  VectorX values;
  bool has_normalizer = false;
  ObservationNormalizer normalizer;
};

inline std::string encode(std::int64_t version, const nn::Parameters<Scalar>& p, const ObservationNormalizer* norm) {
  io::Writer w;
  w.put<std::int64_t>(version);
  w.put<std::int64_t>(p.size());
  w.matrix(p.value);
  w.put<std::uint8_t>(norm ? 1 : 0);
  if (norm) {
    w.put<std::int64_t>(norm->dims());
    norm->save_state(w);
  }
  return io::seal(io::Kind::params, w.data());
}

/// Parameters for a policy of `size` parameters and `observation_dims` observations.
inline PolicyParams decode_params(std::string_view bytes, Index size, Index observation_dims, const std::string& from) {
  io::Reader r(io::unseal(bytes, io::Kind::params, from), from);
  PolicyParams p;
  p.version = r.get<std::int64_t>("policy version");
  const auto n = r.get<std::int64_t>("parameter count");
  if (p.version < 0) r.fail("has a negative policy version");
  if (n != size)
    r.fail("holds " + std::to_string(n) + " policy parameters, this actor's policy has " + std::to_string(size));
  p.values.resize(size);
  r.matrix(p.values, "policy parameters");
  if (!p.values.allFinite()) r.fail("holds non-finite policy parameters");
  const auto has = r.get<std::uint8_t>("normalizer flag");
  if (has > 1) r.fail("has an invalid normalizer flag");
  p.has_normalizer = has == 1;
  if (p.has_normalizer) {
    const auto dims = r.get<std::int64_t>("normalizer size");
    if (dims != observation_dims) r.fail("holds a normalizer of " + std::to_string(dims) + " dims");
    p.normalizer = ObservationNormalizer(observation_dims, 1.0);
    p.normalizer.load_state(r);
  }
  r.expect_end();
  return p;
}

}  // namespace hympo::dist
