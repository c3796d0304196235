/// @file replay.hpp
/// `SequenceReplay<Space>`: a ring of transitions in flat, preallocated storage, sampled as
/// sequences of up to T transitions (T+1 observations) that never cross an episode start (the
/// samples-per-insert `RateLimiter`, the paper's "max transition use", is in rate_limiter.hpp).
///
/// Storage: one slot per observation. Slot g holds observation o_g and, when it is not the
/// last observation of its episode, the transition leaving it: action (as sampled, before
/// clipping), reward, discount and the behaviour log-prob log mu(a|o). An episode of L steps
/// uses L+1 slots; every transition is stored exactly once and a sampled sequence is a start
/// index (slots g..g+T), gathered into the learner's batch.
///
/// Every stored transition starts a sequence (as acme pads episode ends): a sequence that
/// reaches its episode's end before T transitions is padded. The padded transitions have mask
/// 0, reward 0, discount 0 and repeat the last real action and observation; the learner
/// leaves them out of every loss. So each transition, a terminal one or one of an episode
/// shorter than T included, is sampled as a start equally often. A start in the open episode
/// becomes sampleable once its T transitions are stored, or when the episode ends.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/replay/batch.hpp"
#include "hympo/replay/config.hpp"
#include "hympo/replay/contents.hpp"
#include "hympo/replay/rate_limiter.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

template <ActionSpace Space, class S = Scalar>
class SequenceReplay {
 public:
  static constexpr int Dc = Space::continuous_dims;  ///< Dynamic (-1) for DynamicSpace: use shape()
  static constexpr int Dd = Space::discrete_dims;

  SequenceReplay() = default;
  /// capacity: observation slots (>= sequence_length + 1); all storage is allocated here.
  SequenceReplay(Index observation_dims, Index capacity, Index sequence_length)
      : SequenceReplay(ShapeOf<Space>{}, observation_dims, capacity, sequence_length) {
    static_assert(!is_dynamic_space<Space>, "SequenceReplay<DynamicSpace>: give the shape first");
  }
  /// DynamicSpace's constructor (a compile-time space checks that the shape is its own).
  SequenceReplay(const ShapeOf<Space>& shape, Index observation_dims, Index capacity, Index sequence_length)
      : shape_(shape), obs_dims_(observation_dims), cap_(capacity), len_(sequence_length) {
    if (shape_.empty()) throw ConfigError("SequenceReplay: the action space's shape has no dimension");
    if (observation_dims <= 0)
      detail::throw_invalid("SequenceReplay", "observation_dims", static_cast<double>(observation_dims), ">= 1");
    ReplayConfig c;
    c.capacity = capacity;
    c.sequence_length = sequence_length;
    c.validate("SequenceReplay");
    obs_.resize(obs_dims_, cap_);
    cont_.resize(shape_.continuous(), cap_);
    disc_.resize(shape_.discrete(), cap_);
    reward_.resize(cap_);
    discount_.resize(cap_);
    logp_.resize(cap_);
    episode_.assign(static_cast<std::size_t>(cap_), -1);
  }

  /// Starts an episode with its first observation and, optionally, the choices valid there
  /// (`mask`: an entry per logit, nonzero valid; empty: all valid).
  template <class Obs, class M = ChoiceMask>
  void begin_episode(const Obs& observation, const M& mask = M()) {
    check_mask(mask);
    ++episode_id_;
    open_ = true;
    push_observation(observation, mask);
  }

  /// Records the transition leaving the latest observation and the observation it led to
  /// (with its mask, as begin_episode).
  template <class Obs, class M = ChoiceMask>
  void add(const Action<Space, S>& action, double reward, double discount, double behaviour_log_prob,
           const Obs& next_observation, const M& next_mask = M()) {
    if (!open_) throw Error("SequenceReplay::add: call begin_episode() first");
    check_mask(next_mask);
    const Index slot = static_cast<Index>((head_ - 1) % cap_);
    if constexpr (is_dynamic_space<Space>) {
      detail::check_dim("SequenceReplay::add", "action (continuous)", action.continuous.size(), shape_.continuous());
      detail::check_dim("SequenceReplay::add", "action (discrete)", static_cast<long>(action.discrete.size()),
                        shape_.discrete());
    }
    if (masked_)  // the actor samples among the valid choices: anything else is a caller's bug
      for (int j = 0; j < shape_.discrete(); ++j) {
        const int d = action.discrete[static_cast<std::size_t>(j)];
        if (d < 0 || d >= shape_.choices(static_cast<std::size_t>(j)) ||
            masks_(shape_.offsets()[static_cast<std::size_t>(j)] + d, slot) == 0)
          throw Error("SequenceReplay::add: discrete action " + std::to_string(d) + " in dimension " +
                      std::to_string(j) + " is not a valid choice at its observation (action mask)");
      }
    if (shape_.continuous() > 0) cont_.col(slot) = action.continuous;
    for (int j = 0; j < shape_.discrete(); ++j) disc_(j, slot) = action.discrete[static_cast<std::size_t>(j)];
    reward_(slot) = static_cast<S>(reward);
    discount_(slot) = static_cast<S>(discount);
    logp_(slot) = static_cast<S>(behaviour_log_prob);
    ++transitions_added_;
    push_observation(next_observation, next_mask);
  }

  /// Marks the episode finished (the last observation has no transition). Its last T starts,
  /// padded now, become sampleable.
  void end_episode() {
    if (!open_) return;
    open_ = false;
    if (head_ == 0) return;
    const std::int64_t lo = head_ - static_cast<std::int64_t>(size());
    for (std::int64_t g = std::max(lo, head_ - 1 - len_); g + 1 < head_; ++g)
      if (g + len_ >= head_ && is_transition(g) && episode_[idx(g)] == episode_id_) ++valid_;
  }

  /// Number of sequences that can be sampled now.
  std::int64_t sequences() const { return valid_; }
  std::int64_t transitions_added() const { return transitions_added_; }
  Index size() const { return static_cast<Index>(head_ < cap_ ? head_ : cap_); }
  Index capacity() const { return cap_; }
  Index sequence_length() const { return len_; }
  Index observation_dims() const { return obs_dims_; }
  const ShapeOf<Space>& shape() const { return shape_; }
  /// True once an observation came with an action mask: from then on every slot has one (an
  /// observation without a mask has all choices valid) and sample() fills action_masks.
  bool masked() const { return masked_; }
  /// Bytes of storage per observation slot (= per stored transition), without masks (they add
  /// one byte per logit, allocated at the first mask).
  static std::size_t bytes_per_slot(Index observation_dims, const ShapeOf<Space>& shape = {}) {
    return sizeof(S) * static_cast<std::size_t>(observation_dims + shape.continuous() + 3) +
           sizeof(int) * static_cast<std::size_t>(shape.discrete()) + sizeof(std::int64_t);
  }

  /// Is the sequence starting at absolute slot g sampleable? Slot g must hold a transition,
  /// and its T transitions must be stored or its episode finished (then it is padded).
  bool valid_start(std::int64_t g) const {
    const std::int64_t lo = head_ - static_cast<std::int64_t>(size());
    if (g < lo || !is_transition(g)) return false;
    return g + len_ < head_ || !open_ || episode_[idx(g)] != episode_id_;
  }

  /// Checkpoints: the whole storage and its counters (W / R: io::Writer / io::Reader). Loading
  /// needs a replay of the same observation size, capacity and sequence length.
  template <class W>
  void save_state(W& w) const {
    w.template put<std::int64_t>(obs_dims_);
    w.template put<std::int64_t>(cap_);
    w.template put<std::int64_t>(len_);
    w.template put<std::int64_t>(head_);
    w.template put<std::int64_t>(episode_id_);
    w.template put<std::int64_t>(valid_);
    w.template put<std::int64_t>(transitions_added_);
    w.template put<std::uint8_t>(open_ ? 1 : 0);
    // Only the slots in use: a fresh replay of capacity 1e6 holding 5000 transitions stays small.
    const Index used = size();
    w.matrix(obs_.leftCols(used));
    w.matrix(cont_.leftCols(used));
    w.matrix(disc_.leftCols(used));
    w.matrix(reward_.leftCols(used));
    w.matrix(discount_.leftCols(used));
    w.matrix(logp_.leftCols(used));
    w.bytes(episode_.data(), sizeof(std::int64_t) * static_cast<std::size_t>(used));
    w.template put<std::uint8_t>(masked_ ? 1 : 0);  // checkpoint format 4
    if (masked_) w.matrix(masks_.leftCols(used));
  }
  /// `version`: the checkpoint's format (3 has no masks).
  template <class R>
  void load_state(R& r, std::uint32_t version = 4) {
    const auto od = r.template get<std::int64_t>("replay observation size"),
               cap = r.template get<std::int64_t>("replay capacity"),
               len = r.template get<std::int64_t>("replay sequence length");
    if (od != obs_dims_ || cap != cap_ || len != len_)
      r.fail("the replay was saved with observation size " + std::to_string(od) + ", capacity " + std::to_string(cap) +
             ", sequence length " + std::to_string(len) + "; this agent has " + std::to_string(obs_dims_) + ", " +
             std::to_string(cap_) + ", " + std::to_string(len_));
    const auto head = r.template get<std::int64_t>("replay head"),
               ep = r.template get<std::int64_t>("replay episode id"),
               valid = r.template get<std::int64_t>("replay valid"),
               added = r.template get<std::int64_t>("replay transitions");
    const auto open = r.template get<std::uint8_t>("replay open");
    if (head < 0 || head > (std::int64_t{1} << 62) || valid < 0 || valid > head || added < 0 || added > head ||
        ep < -1 || ep > head || open > 1)
      r.fail("inconsistent replay counters");
    const Index used = static_cast<Index>(head < cap_ ? head : cap_);
    MatrixXT<S> o(obs_dims_, used);
    Eigen::Matrix<S, Dc, Eigen::Dynamic> c(shape_.continuous(), used);
    Eigen::Matrix<int, Dd, Eigen::Dynamic> d(shape_.discrete(), used);
    RowVectorXT<S> rw(used), dc(used), lp(used);
    r.matrix(o, "replay observations");
    r.matrix(c, "replay continuous actions");
    r.matrix(d, "replay discrete actions");
    r.matrix(rw, "replay rewards");
    r.matrix(dc, "replay discounts");
    r.matrix(lp, "replay behaviour log-probs");
    std::vector<std::int64_t> e(static_cast<std::size_t>(used));
    r.bytes(e.data(), sizeof(std::int64_t) * e.size(), "replay episode ids");
    const auto has_masks = version >= 4 ? r.template get<std::uint8_t>("replay mask flag") : std::uint8_t{0};
    if (has_masks > 1) r.fail("has an invalid replay mask flag");
    ActionMask m;
    if (has_masks) {
      r.need(static_cast<double>(shape_.logits()) * static_cast<double>(used), "the replay's action masks");
      m.resize(shape_.logits(), used);
      r.matrix(m, "replay action masks");
    }
    detail::check_replay_contents(r, shape_, cap_, len_, head, ep, valid, open != 0, o, c, d, rw, dc, lp, e, m);
    head_ = head;
    episode_id_ = ep;
    valid_ = valid;
    transitions_added_ = added;
    open_ = open != 0;
    obs_.leftCols(used) = o;
    cont_.leftCols(used) = c;
    disc_.leftCols(used) = d;
    reward_.leftCols(used) = rw;
    discount_.leftCols(used) = dc;
    logp_.leftCols(used) = lp;
    std::copy(e.begin(), e.end(), episode_.begin());
    masked_ = has_masks != 0;
    if (masked_) {
      masks_.setOnes(shape_.logits(), cap_);
      masks_.leftCols(used) = m;
    } else {
      masks_.resize(0, 0);
    }
  }

  /// Fills `out` with `batch` sequences sampled uniformly (with replacement) among the valid
  /// starts, padded past their episode's end (see the file comment).
  void sample(Rng& rng, Index batch, SequenceBatch<Space, S>& out) const {
    if (valid_ <= 0) throw Error("SequenceReplay::sample: no complete sequence stored yet");
    if constexpr (is_dynamic_space<Space>) {
      if (out.actions.continuous_rows() != shape_.continuous() || out.actions.discrete_rows() != shape_.discrete())
        out.actions.set_shape(shape_);
    }
    out.resize(obs_dims_, batch, len_);
    if (masked_)
      out.action_masks.resize(shape_.logits(), batch * (len_ + 1));
    else
      out.action_masks.resize(0, 0);
    const bool has_c = shape_.continuous() > 0, has_d = shape_.discrete() > 0;
    const std::int64_t lo = head_ - static_cast<std::int64_t>(size());
    const std::uint64_t span = static_cast<std::uint64_t>(head_ - 1 - lo);
    for (Index b = 0; b < batch; ++b) {
      std::int64_t g;
      do {  // rejection sampling: uniform over valid starts; valid starts are the vast majority
        g = lo + static_cast<std::int64_t>(rng.uniform_int(span));
      } while (!valid_start(g));
      // Real transitions: while the slot holds one of this episode (at least the first).
      Index real = 1;
      while (real < len_ && is_transition(g + real) && episode_[idx(g + real)] == episode_[idx(g)]) ++real;
      for (Index t = 0; t <= len_; ++t) {
        const Index s = idx(g + std::min(t, real));
        out.observations.col(t * batch + b) = obs_.col(s);
        if (masked_) out.action_masks.col(t * batch + b) = masks_.col(s);
        if (t == len_) break;
        const Index c = t * batch + b;
        if (t < real) {
          if (has_c) out.actions.continuous.col(c) = cont_.col(s);
          if (has_d) out.actions.discrete.col(c) = disc_.col(s);
          out.rewards(c) = reward_(s);
          out.discounts(c) = discount_(s);
          out.behaviour_log_probs(c) = logp_(s);
        } else {  // padding: the last real action, nothing else
          const Index last = idx(g + real - 1);
          if (has_c) out.actions.continuous.col(c) = cont_.col(last);
          if (has_d) out.actions.discrete.col(c) = disc_.col(last);
          out.rewards(c) = S(0);
          out.discounts(c) = S(0);
          out.behaviour_log_probs(c) = S(0);
          out.mask(c) = S(0);
        }
      }
    }
  }

 private:
  Index idx(std::int64_t g) const { return static_cast<Index>(g % cap_); }
  /// Slot g (stored) holds a transition: the next slot is stored and of the same episode.
  bool is_transition(std::int64_t g) const { return g + 1 < head_ && episode_[idx(g)] == episode_[idx(g + 1)]; }

  template <class M>
  void check_mask(const M& m) const {
    if (m.size() > 0) hympo::detail::check_dim("SequenceReplay", "action mask (size)", m.size(), shape_.logits());
  }
  template <class Obs, class M>
  void push_observation(const Obs& o, const M& m) {
    hympo::detail::check_dim("SequenceReplay", "observation (size)", o.size(), obs_dims_);
    const std::int64_t g = head_;
    // Evict slot g - cap: the sequence starting there disappears.
    if (g >= cap_ && valid_start(g - cap_)) --valid_;
    const Index s = idx(g);
    obs_.col(s) = o.template cast<S>();
    if (m.size() > 0 && !masked_) {  // the first mask: storage for all slots, every choice valid so far
      masks_.setOnes(shape_.logits(), cap_);
      masked_ = true;
    }
    if (m.size() > 0)
      for (Index i = 0; i < m.size(); ++i) masks_(i, s) = m(i) != 0 ? 1 : 0;
    else if (masked_)
      masks_.col(s).setOnes();
    episode_[static_cast<std::size_t>(s)] = episode_id_;
    ++head_;
    // The sequence of T transitions ending at slot g (starting at g - T) becomes complete; in
    // a finished episode's slots it was counted at the end of that episode.
    if (g - len_ >= 0 && g - len_ >= head_ - static_cast<std::int64_t>(size()) && is_transition(g - len_) &&
        episode_[idx(g - len_)] == episode_id_)
      ++valid_;
  }

  [[no_unique_address]] ShapeOf<Space> shape_{};
  Index obs_dims_ = 0, cap_ = 0, len_ = 0;
  MatrixXT<S> obs_;
  Eigen::Matrix<S, Dc, Eigen::Dynamic> cont_;
  Eigen::Matrix<int, Dd, Eigen::Dynamic> disc_;
  RowVectorXT<S> reward_, discount_, logp_;
  ActionMask masks_;  ///< logits x capacity once masked_
  std::vector<std::int64_t> episode_;
  std::int64_t head_ = 0, episode_id_ = -1, valid_ = 0, transitions_added_ = 0;
  bool open_ = false, masked_ = false;
};

}  // namespace hympo
