/// @file learner.hpp
/// `Learner<Space>`: one Hybrid MPO step (docs/design.md section 3) on B replayed sequences of T
/// transitions: Retrace critic update with target networks, E-step (weights + temperature
/// dual) and the decoupled M-step with its Lagrange multipliers, then a hard target copy every
/// `target_update_period` steps. All buffers are sized on the first step; later steps at the
/// same batch shape allocate nothing.
///
/// Data flow (time-major columns t*B + b; states 0..T-1 are the first B*T observation columns,
/// states 1..T the last B*T):
///   target policy at all B(T+1) states -> N samples per state -> target critic Q'(s, clip(a))
///   states 0..T-1: E-step weights and M-step;  states 1..T: V(s') = mean_k Q'(s', a_k)
///   target critic at the replayed actions + log pi'(a_t|s_t) -> Retrace targets G_t
///   online critic: loss 1/2 mean (Q(s_t, clip(a_t)) - G_t)^2, one Adam step.
/// Padded transitions (SequenceBatch::mask 0, past an episode's end) are left out of the
/// Retrace recursion, the critic loss, the E-step and the M-step: they contribute exactly 0.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>

#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/mpo/config.hpp"
#include "hympo/mpo/duals.hpp"
#include "hympo/mpo/estep.hpp"
#include "hympo/mpo/mstep.hpp"
#include "hympo/mpo/replicas.hpp"
#include "hympo/mpo/retrace.hpp"
#include "hympo/mpo/stats.hpp"
#include "hympo/mpo/threads.hpp"
#include "hympo/networks/policy_network.hpp"
#include "hympo/networks/q_network.hpp"
#include "hympo/nn/adam.hpp"
#include "hympo/replay/replay.hpp"
#include "hympo/spaces/spec.hpp"

namespace hympo::mpo {

template <ActionSpace Space, class S = Scalar>
class Learner {
 public:
  /// `spec`: the observation size and action bounds (an EnvSpec is one); for DynamicSpace also
  /// the choices of each categorical dimension (`SpaceSpec::action_choices`).
  Learner(const SpaceSpec& spec, const MpoConfig& mpo, const PolicyConfig& policy, const QConfig& critic,
          std::uint64_t seed)
      : cfg_(mpo),
        spec_(spec),
        shape_(checked_shape(spec)),
        policy_(shape_, spec.observation_dims, policy),
        target_policy_(shape_, spec.observation_dims, policy),
        critic_(shape_, spec.observation_dims, critic),
        target_critic_samples_(shape_, spec.observation_dims, critic),
        target_critic_replay_(shape_, spec.observation_dims, critic),
        rng_(seed, 0x1ea7) {
    mpo.validate();
    const Index Dc = shape_.continuous(), Dd = shape_.discrete();
    for (auto* d : {&old_all_, &old_, &cur_}) d->set_shape(shape_);
    for (auto* a : {&samples_, &samples_x_, &samples_clip_, &samples_now_, &replay_clip_}) a->set_shape(shape_);
    target_policy_.set_training(false);
    target_critic_samples_.set_training(false);
    target_critic_replay_.set_training(false);
    Rng init(seed, 0x1417);
    policy_.init(init);
    critic_.init(init);
    sync_targets();
    policy_opt_ = nn::Adam<S>(policy_.params().size(), mpo.policy_optimizer);
    critic_opt_ = nn::Adam<S>(critic_.params().size(), mpo.critic_optimizer);
    // Dual layout: [eta, alpha_mean (k), alpha_std (k), alpha_discrete (0/1), eta_penalty (0/1)],
    // k = Dc per-dim, else 1.
    k_ = Dc == 0 ? 0 : (mpo.per_dim_constraints ? Dc : 1);
    penalty_ = Dc > 0 && mpo.action_penalty;
    exact_ = Dd > 0 && shape_.joint_choices() <= mpo.exact_discrete_limit;
    duals_raw_.resize(1 + 2 * k_ + (Dd > 0 ? 1 : 0) + (penalty_ ? 1 : 0));
    if (penalty_) duals_raw_(duals_raw_.size() - 1) = static_cast<S>(dual_raw(mpo.init_temperature));
    duals_raw_(0) = static_cast<S>(dual_raw(mpo.init_temperature));
    for (Index i = 0; i < k_; ++i) {
      duals_raw_(1 + i) = static_cast<S>(dual_raw(mpo.init_alpha_mean));
      duals_raw_(1 + k_ + i) = static_cast<S>(dual_raw(mpo.init_alpha_std));
    }
    if (Dd > 0) duals_raw_(1 + 2 * k_) = static_cast<S>(dual_raw(mpo.init_alpha_discrete));
    dual_grad_ = VectorXT<S>::Zero(duals_raw_.size());
    dual_opt_ = nn::Adam<S>(duals_raw_.size(), mpo.dual_optimizer);
    low_ = spec.action_low.cast<S>();
    high_ = spec.action_high.cast<S>();
  }

  /// Threads for each step's network passes, the calling thread included: 1 runs everything on
  /// the caller (the default); 0 picks a count on the next step from its size (StepThreads),
  /// at most `max_auto` when that is > 0.
  /// Every count gives the same results, bit for bit: the work is split into tasks by shape
  /// alone and partial sums are added in task order.
  void set_threads(int threads, int max_auto = 0) {
    threads_.request(threads, max_auto);
    attach_pool();
  }
  /// Data-parallel replicas (replicas.hpp): the gradients of each step go through `r` (not
  /// owned; nullptr: none) before clipping.
  void set_gradient_reducer(GradientReducer<S>* r) { reducer_ = r; }
  /// Threads the steps run on now (before the first step with set_threads(0): 1).
  int threads() const { return threads_.size(); }
  static int auto_threads(double flops, int hardware) { return StepThreads::auto_threads(flops, hardware); }

  /// One learner step on a replayed batch (see the file comment).
  UpdateStats step(const SequenceBatch<Space, S>& batch) {
    const Index B = batch.batch, T = batch.length, BT = B * T, BT1 = B * (T + 1);
    const int N = cfg_.action_samples;
    const int J = exact_ ? static_cast<int>(shape_.joint_choices()) : 1, M = N * J;  // critic values per state
    const Index Dc = shape_.continuous(), Dd = shape_.discrete();
    if (threads_.pending()) {
      double per_column = 0;  // multiply-adds of the critic per sampled action
      const auto& h = critic_.config().hidden;
      for (std::size_t l = 1; l < h.size(); ++l) per_column += static_cast<double>(h[l - 1] * h[l]);
      threads_.choose(2.0 * per_column * static_cast<double>(BT1 * M));
    }
    if (policy_.pool() != threads_.pool()) attach_pool();  // a moved learner's networks lost it
    hympo::detail::check_dim("Learner::step", "observations (rows)", batch.observations.rows(), spec_.observation_dims);
    hympo::detail::check_dim("Learner::step", "observations (columns)", batch.observations.cols(), BT1);
    const auto obs_all = batch.observations.leftCols(BT1);
    const auto obs_now = batch.observations.leftCols(BT);
    const S gamma = static_cast<S>(cfg_.discount), lambda = static_cast<S>(cfg_.retrace_lambda);
    UpdateStats st;

    const bool masked = batch.action_masks.size() > 0;
    if (masked) {
      hympo::detail::check_dim("Learner::step", "action masks (rows)", batch.action_masks.rows(), shape_.logits());
      hympo::detail::check_dim("Learner::step", "action masks (columns)", batch.action_masks.cols(), BT1);
    }

    // ---- Targets: target policy, N samples per state, target critic.
    target_policy_.forward(obs_all, old_all_);
    if (masked) old_all_.mask(batch.action_masks.leftCols(BT1), "Learner::step (target policy)");
    old_all_.sample(rng_, N, samples_);
    if (exact_) expand_discrete(old_all_, samples_, BT1, N, samples_x_, log_prior_);
    const ActionBatch<Space, S>& drawn = exact_ ? samples_x_ : samples_;
    clip_into(drawn, samples_clip_);
    const MatrixXT<S>& qs = target_critic_samples_.forward(obs_all, samples_clip_, M);
    // old_ = target policy at states 0..T-1 (the M-step's "old" and Retrace's pi').
    old_.min_std = old_all_.min_std;
    old_.resize(BT);
    if (Dc > 0) {
      old_.mean = old_all_.mean.leftCols(BT);
      old_.std_raw = old_all_.std_raw.leftCols(BT);
      old_.std = old_all_.std.leftCols(BT);
    }
    if (Dd > 0) {
      old_.logits = old_all_.logits.leftCols(BT);
      old_.log_probs = old_all_.log_probs.leftCols(BT);
    }
    old_.log_prob(batch.actions, 1, log_pi_);
    v_next_.resize(BT);
    if (exact_) {  // V(s') = sum_kj pi_old(j|s') / N Q(s', c_k, j)
      for (Index c = 0; c < BT; ++c) {
        S v = 0;
        for (Index i = (c + B) * M; i < (c + B + 1) * M; ++i) v += std::exp(log_prior_(i)) * qs(0, i);
        v_next_(c) = v;
      }
    } else {
      for (Index c = 0; c < BT; ++c) v_next_(c) = qs.middleCols((c + B) * N, N).mean();
    }
    clip_into(batch.actions, replay_clip_);
    q_replay_target_ = target_critic_replay_.forward(obs_now, replay_clip_, 1);
    hympo::detail::check_dim("Learner::step", "mask (size)", batch.mask.size(), BT);
    retrace_targets(B, T, q_replay_target_, v_next_, batch.rewards, batch.discounts, log_pi_, batch.behaviour_log_probs,
                    batch.mask, gamma, lambda, targets_);

    // ---- Critic: 1/2 mean (Q - G)^2 over the real transitions (padding has mask 0).
    const Index real = batch.real_transitions();
    if (real == 0) throw Error("Learner::step: the batch holds no real transition (every mask is 0)");
    const bool padded = real < BT;
    const MatrixXT<S>& q = critic_.forward(obs_now, replay_clip_, 1);
    dq_.resize(1, BT);
    double loss = 0, q_sum = 0, target_sum = 0;
    for (Index c = 0; c < BT; ++c) {
      if (padded && batch.mask(c) == S(0)) {
        dq_(0, c) = S(0);
        continue;
      }
      const S e = q(0, c) - targets_(c);
      loss += 0.5 * static_cast<double>(e) * static_cast<double>(e);
      dq_(0, c) = e / static_cast<S>(real);
      q_sum += static_cast<double>(q(0, c));
      target_sum += static_cast<double>(targets_(c));
    }
    st.critic_loss = loss / static_cast<double>(real);
    st.q_mean = padded ? q_sum / static_cast<double>(real) : static_cast<double>(q.mean());
    st.target_mean = padded ? target_sum / static_cast<double>(real) : static_cast<double>(targets_.mean());
    critic_.params().zero_grad();
    critic_.backward(obs_now, replay_clip_, 1, dq_);
    clip_grad(critic_.params().grad);
    critic_opt_.step(critic_.params().value, critic_.params().grad);

    // ---- E-step on states 0..T-1 (the first BT*N sampled Q-values).
    const S eta = dual_value(duals_raw_(0));
    const S* mask = padded ? batch.mask.data() : nullptr;
    const auto e = exact_ ? estep_with_prior(qs.row(0).head(BT * M), log_prior_.data(), BT, M, eta,
                                             static_cast<S>(cfg_.epsilon), weights_, mask)
                          : estep(qs.row(0).head(BT * N), BT, N, eta, static_cast<S>(cfg_.epsilon), weights_, mask);
    dual_grad_.setZero();
    dual_grad_(0) = e.dual_grad * dual_slope(duals_raw_(0));
    st.temperature = static_cast<double>(eta);
    st.kl_q_rel = static_cast<double>(e.kl_q) / cfg_.epsilon;
    if (penalty_) penalty_estep(BT, M, mask, drawn, st);

    // ---- M-step (decoupled), on the online policy at states 0..T-1.
    samples_now_.resize(BT * M);
    if (Dc > 0) samples_now_.continuous = drawn.continuous.leftCols(BT * M);
    if (Dd > 0) samples_now_.discrete = drawn.discrete.leftCols(BT * M);
    policy_.forward(obs_now, cur_);
    if (masked) cur_.mask(batch.action_masks.leftCols(BT), "Learner::step (online policy)");
    mstep_.compute(old_, cur_, samples_now_, M, weights_, duals_raw_, k_, cfg_, dual_grad_, st,
                   padded ? &batch.mask : nullptr);
    policy_.params().zero_grad();
    policy_.backward(obs_now, mstep_.grad());
    clip_grad(policy_.params().grad);
    policy_opt_.step(policy_.params().value, policy_.params().grad);

    // ---- Duals: one Adam step, raw values clamped.
    if (reducer_) reducer_->reduce(dual_grad_.data(), dual_grad_.size());
    dual_opt_.step(duals_raw_, dual_grad_);
    clamp_duals(duals_raw_, cfg_.dual_raw_min);

    ++steps_;
    if (steps_ % cfg_.target_update_period == 0) sync_targets();
    return st;
  }

  /// Checkpoints: everything the next steps depend on: online and target networks, the three
  /// Adam states, the duals, the sampling RNG and the step counter (W / R: io::Writer /
  /// io::Reader). Loading needs a learner built with the same spec and configuration.
  template <class W>
  void save_state(W& w) const {
    w.template put<std::int64_t>(steps_);
    io::put_rng(w, rng_);
    w.matrix(duals_raw_);
    for (const auto* p : {&policy_.params(), &target_policy_.params()}) w.matrix(p->value);
    for (const auto* p : {&critic_.params(), &target_critic_samples_.params(), &target_critic_replay_.params()})
      w.matrix(p->value);
    for (const auto* o : {&policy_opt_, &critic_opt_, &dual_opt_}) io::put_adam(w, *o);
  }
  template <class R>
  void load_state(R& r) {
    const auto steps = r.template get<std::int64_t>("learner steps");
    if (steps < 0 || steps > (std::int64_t{1} << 62)) r.fail("impossible learner step count");
    io::get_rng(r, rng_);
    r.matrix(duals_raw_, "duals");
    r.matrix(policy_.params().value, "policy parameters");
    r.matrix(target_policy_.params().value, "target policy parameters");
    r.matrix(critic_.params().value, "critic parameters");
    r.matrix(target_critic_samples_.params().value, "target critic parameters");
    r.matrix(target_critic_replay_.params().value, "target critic parameters (replay)");
    io::get_adam(r, policy_opt_, "policy optimizer");
    io::get_adam(r, critic_opt_, "critic optimizer");
    io::get_adam(r, dual_opt_, "dual optimizer");
    steps_ = steps;
  }

  /// Copies the online networks into the target networks.
  void sync_targets() {
    target_policy_.params().copy_values_from(policy_.params());
    target_critic_samples_.params().copy_values_from(critic_.params());
    target_critic_replay_.params().copy_values_from(critic_.params());
  }

  std::int64_t steps() const { return steps_; }
  PolicyNetwork<Space, S>& policy() { return policy_; }
  const PolicyNetwork<Space, S>& policy() const { return policy_; }
  const PolicyNetwork<Space, S>& target_policy() const { return target_policy_; }
  QNetwork<Space, S>& critic() { return critic_; }
  const QNetwork<Space, S>& critic() const { return critic_; }
  const MpoConfig& config() const { return cfg_; }
  const VectorXT<S>& duals_raw() const { return duals_raw_; }
  S temperature() const { return dual_value(duals_raw_(0)); }
  /// The action space's sizes (for DynamicSpace, from the spec).
  const ShapeOf<Space>& shape() const { return shape_; }
  /// Joint discrete choices K_1 x ... x K_d (1 without discrete dims).
  Index joint_choices() const { return shape_.joint_choices(); }

 private:
  static ShapeOf<Space> checked_shape(const SpaceSpec& spec) {
    validate_spec<Space>(spec);
    return space_shape<Space>(spec);
  }
  void clip_into(const ActionBatch<Space, S>& in, ActionBatch<Space, S>& out) const {
    out.resize(in.cols());
    if (shape_.continuous() > 0) {
      for (Index c = 0; c < in.cols(); ++c) out.continuous.col(c) = in.continuous.col(c).cwiseMax(low_).cwiseMin(high_);
    }
    if (shape_.discrete() > 0) out.discrete = in.discrete;
  }
  // The action penalty's E-step: cost -||a - clip(a)|| per sample, weights added to the task's.
  void penalty_estep(Index BT, int N, const S* mask, const ActionBatch<Space, S>& drawn, UpdateStats& st) {
    const Index ip = duals_raw_.size() - 1;
    const double violation = penalty_costs(drawn, samples_clip_, BT * N, N, mask, penalty_q_);
    const S eta = dual_value(duals_raw_(ip));
    const S epsilon = static_cast<S>(cfg_.epsilon_penalty);
    const auto e = exact_ ? estep_with_prior(penalty_q_, log_prior_.data(), BT, N, eta, epsilon, penalty_weights_, mask)
                          : estep(penalty_q_, BT, N, eta, epsilon, penalty_weights_, mask);
    weights_ += penalty_weights_;
    dual_grad_(ip) = e.dual_grad * dual_slope(duals_raw_(ip));
    st.penalty_temperature = static_cast<double>(eta);
    st.penalty_violation = violation;
  }
  void attach_pool() {
    for (auto* p : {&policy_, &target_policy_}) p->set_pool(threads_.pool());
    for (auto* q : {&critic_, &target_critic_samples_, &target_critic_replay_}) q->set_pool(threads_.pool());
  }
  void clip_grad(VectorXT<S>& g) const {  // the replicas' mean first, when data-parallel
    if (reducer_) reducer_->reduce(g.data(), g.size());
    if (cfg_.grad_clip <= 0) return;
    const double norm = static_cast<double>(g.norm());
    if (norm > cfg_.grad_clip) g *= static_cast<S>(cfg_.grad_clip / norm);
  }

  MpoConfig cfg_;
  SpaceSpec spec_;
  [[no_unique_address]] ShapeOf<Space> shape_;
  PolicyNetwork<Space, S> policy_, target_policy_;
  QNetwork<Space, S> critic_, target_critic_samples_, target_critic_replay_;
  nn::Adam<S> policy_opt_, critic_opt_, dual_opt_;
  Rng rng_;
  Index k_ = 0;
  bool penalty_ = false, exact_ = false;
  VectorXT<S> duals_raw_, dual_grad_;
  Eigen::Matrix<S, Space::continuous_dims, 1> low_, high_;
  std::int64_t steps_ = 0;
  StepThreads threads_;
  GradientReducer<S>* reducer_ = nullptr;
  // Workspaces (sized on the first step).
  HybridDistribution<Space, S> old_all_, old_, cur_;
  ActionBatch<Space, S> samples_, samples_x_, samples_clip_, samples_now_, replay_clip_;
  RowVectorXT<S> log_pi_, v_next_, targets_, weights_, penalty_q_, penalty_weights_, log_prior_;
  RowVectorXT<S> q_replay_target_;
  MatrixXT<S> dq_;
  MStep<Space, S> mstep_;
};

}  // namespace hympo::mpo

namespace hympo {
using mpo::Learner;
using mpo::UpdateStats;
}  // namespace hympo
