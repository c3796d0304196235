/// @file q_network.hpp
/// `QNetwork<Space>`: Q(s, a) with input [observation; continuous action; one-hot of each
/// discrete action]. The first layer is split into an observation part W_o, a continuous-action
/// part W_c and a discrete part W_d: for S states with n actions each, W_o * obs is computed once
/// per state (S columns, not S*n), W_c * a_c is one thin GEMM, and W_d * onehot(a_d) is a column
/// gather. The rest is the paper's torso (LayerNorm + tanh on layer 0, then ELU) and a linear output.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/field.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/mlp.hpp"
#include "hympo/nn/parameters.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

struct QConfig {
  std::vector<Index> hidden{500, 500, 500};  ///< Hybrid MPO appendix: Q function net 500-500-500
  bool layer_norm_first = true;

  /// Each field's allowed values and meaning (core/field.hpp).
  static constexpr FieldRule rules[] = {
      {.name = "hidden",
       .lo = 1,
       .hi = 65536,
       .allowed = "at least one layer, each of [1, 65536] units",
       .meaning = "the critic's layer widths (paper: 500-500-500)"},
      {.name = "layer_norm_first",
       .lo = 0,
       .hi = 1,
       .allowed = "true or false",
       .meaning = "layer norm and tanh on the first layer, ELU after it (paper's appendix); false: ELU throughout"},
  };

  /// Throws ConfigError("<prefix>.<field> ... allowed: <range>").
  void validate(const std::string& prefix = "QConfig") const {
    detail::FieldCheck(prefix, rules).each("hidden", hidden);
  }
};

template <ActionSpace Space, class S = Scalar>
class QNetwork {
 public:
  using space = Space;
  static constexpr int Dc = Space::continuous_dims;  ///< Dynamic (-1) for DynamicSpace: use shape()
  static constexpr int Dd = Space::discrete_dims;
  static constexpr int L = Space::onehot_dims;
  /// Up to this many continuous dims, W_c a_c is summed column by column inside the fused
  /// first-layer pass; beyond it, one GEMM per chunk computes it first.
  static constexpr int fused_continuous_dims = 4;

  QNetwork() = default;
  QNetwork(Index observation_dims, const QConfig& cfg) : QNetwork(ShapeOf<Space>{}, observation_dims, cfg) {
    static_assert(!is_dynamic_space<Space>, "QNetwork<DynamicSpace>: give the shape (QNetwork(shape, obs, cfg))");
  }
  /// DynamicSpace's constructor (a compile-time space checks that the shape is its own).
  QNetwork(const ShapeOf<Space>& shape, Index observation_dims, const QConfig& cfg)
      : cfg_(cfg), shape_(shape), obs_dims_(observation_dims) {
    if (shape_.empty()) throw ConfigError("QNetwork: the action space's shape has no dimension");
    const Index dc = shape_.continuous(), l = shape_.logits();
    if (observation_dims <= 0)
      detail::throw_invalid("QNetwork", "observation_dims", static_cast<double>(observation_dims), ">= 1");
    cfg.validate();
    const Index h0 = cfg.hidden[0];
    wo_ = nn::Linear<S>(layout_, observation_dims, h0);  // owns the first layer's bias
    wc_off_ = layout_.reserve(h0 * dc);
    wd_off_ = layout_.reserve(h0 * l);
    torso_ = nn::Mlp<S>(layout_, nn::MlpConfig{observation_dims + dc + l, cfg.hidden, cfg.layer_norm_first, true});
    out_ = nn::Linear<S>(layout_, torso_.output(), 1);
    params_ = nn::Parameters<S>(layout_);
  }

  /// Fan-in uniform init over the whole first-layer input (observation + action encoding).
  void init(Rng& rng) {
    const Index h0 = cfg_.hidden[0];
    const Index dc = shape_.continuous(), l = shape_.logits();
    const double bound = 1.0 / std::sqrt(static_cast<double>(obs_dims_ + dc + l));
    auto fill = [&](auto m) {
      for (Index j = 0; j < m.cols(); ++j)
        for (Index i = 0; i < m.rows(); ++i) m(i, j) = static_cast<S>(rng.uniform(-bound, bound));
    };
    fill(wo_.weight(params_.value));
    wo_.bias(params_.value).setZero();
    fill(Eigen::Map<MatrixXT<S>>(params_.value.data() + wc_off_, h0, dc));
    fill(Eigen::Map<MatrixXT<S>>(params_.value.data() + wd_off_, h0, l));
    torso_.init(params_, rng);
    out_.init(params_, rng);
  }

  /// Q for n actions per state: obs is observation_dims x S, actions has S*n columns (state-major:
  /// column s*n + k belongs to state s). Returns 1 x S*n (valid until the next call).
  template <class Obs>
  const MatrixXT<S>& forward(const Obs& obs, const ActionBatch<Space, S>& actions, int n) {
    hympo::detail::check_dim("QNetwork::forward", "observations (rows)", obs.rows(), obs_dims_);
    hympo::detail::check_dim("QNetwork::forward", "actions (columns)", actions.cols(), obs.cols() * n);
    const Index h0 = cfg_.hidden[0];
    const Index m = actions.cols();
    const Index dc = shape_.continuous(), l = shape_.logits();
    obs_proj_.resize(h0, obs.cols());
    // W_o obs + b once per state, not once per sampled action (column blocks in parallel).
    wo_.forward_into(params_, obs, obs_proj_, torso_.pool(), torso_.workspaces());
    const Eigen::Map<const MatrixXT<S>> wd(params_.value.data() + wd_off_, h0, l);
    const Eigen::Map<const MatrixXT<S>> wc(params_.value.data() + wc_off_, h0, dc);
    // Layer 0 built column by column (observation product + bias + one-hot columns + W_c a_c)
    // in one expression, so each column is written once; fused with its LayerNorm and tanh.
    // With more than a few continuous dims, W_c a_c is a GEMM per chunk instead (a sum of dc
    // scaled columns per column costs dc passes: 61 dims made the step 30x slower).
    q_.resize(1, m);
    auto output = [&](Index c0, Index nc, const auto& h, nn::GemmWorkspace<S>& ws) {
      out_.forward_into(params_, h, q_.middleCols(c0, nc), ws);  // output layer on each chunk while in cache
    };
    if constexpr (is_dynamic_space<Space>) {
      forward_dynamic(actions, n, wd, wc, output);
    } else if constexpr (Space::continuous_dims <= fused_continuous_dims) {
      constexpr int SDc = Space::continuous_dims, SDd = Space::discrete_dims;
      torso_.forward_fused_first(
          params_, m,
          [&](Index c, auto& z) {
            [&]<std::size_t... J, std::size_t... I>(std::index_sequence<J...>, std::index_sequence<I...>) {
              z = ((obs_proj_.col(c / n) + ... + wd.col(logits_offsets<Space>[J] + actions.discrete(Index(J), c))) +
                   ... + (actions.continuous(Index(I), c) * wc.col(Index(I))));
            }
            (std::make_index_sequence<static_cast<std::size_t>(SDd)>{},
             std::make_index_sequence<static_cast<std::size_t>(SDc)>{});
          },
          output);
    } else {
      constexpr int SDd = Space::discrete_dims;
      auto gemm_continuous = [&](Index c0, Index nc, auto&& z, nn::GemmWorkspace<S>& ws) {  // z = W_c a_c
        z.setZero();
        nn::gemm(z, wc, false, actions.continuous.middleCols(c0, nc), false, S(1), ws);
      };
      torso_.forward_fused_first(
          params_, m,
          [&](Index c, auto& z) {
            [&]<std::size_t... J>(std::index_sequence<J...>) {
              z += (obs_proj_.col(c / n) + ... + wd.col(logits_offsets<Space>[J] + actions.discrete(Index(J), c)));
            }
            (std::make_index_sequence<static_cast<std::size_t>(SDd)>{});
          },
          output, gemm_continuous);
    }
    return q_;
  }

  /// Backward of the last forward() given dL/dQ (1 x S*n); adds to params().grad.
  template <class Obs, class DQ>
  void backward(const Obs& obs, const ActionBatch<Space, S>& actions, int n, const DQ& dq) {
    hympo::detail::check_dim("QNetwork::backward", "dQ (columns)", dq.cols(), actions.cols());
    const Index h0 = cfg_.hidden[0];
    const Index m = actions.cols();
    out_.backward(params_, torso_.output_value(), dq, &torso_.output_grad(), torso_.pool(), torso_.workspaces());
    const MatrixXT<S>& dz = torso_.backward_to_first(params_);
    auto db = wo_.bias(params_.grad);
    auto dwo = wo_.weight(params_.grad);
    const Index dc = shape_.continuous(), dd = shape_.discrete(), l = shape_.logits();
    Eigen::Map<MatrixXT<S>> dwd(params_.grad.data() + wd_off_, h0, l);
    Eigen::Map<MatrixXT<S>> dwc(params_.grad.data() + wc_off_, h0, dc);
    d_obs_proj_.resize(h0, obs.cols());
    // Everything below is per row of layer 0: row blocks in parallel.
    const nn::Blocks rows = nn::row_blocks(h0);
    nn::parallel_for(torso_.pool(), rows.count(), [&](Index t, int w) {
      const Index r0 = rows.begin(t), nr = rows.size(t);
      auto dop = d_obs_proj_.middleRows(r0, nr);
      dop.setZero();
      for (Index c = 0; c < m; ++c) {
        const auto d = dz.col(c).segment(r0, nr);
        dop.col(c / n) += d;
        for (std::size_t j = 0; j < static_cast<std::size_t>(dd); ++j)
          dwd.col(shape_.offset(j) + actions.discrete(static_cast<Index>(j), c)).segment(r0, nr) += d;
      }
      auto dbr = db.segment(r0, nr);
      for (Index s = 0; s < obs.cols(); ++s) dbr += dop.col(s);
      auto dwor = dwo.middleRows(r0, nr);
      nn::gemm(dwor, dop, false, obs, true, S(1), torso_.workspace(w));
      if (dc > 0) {
        auto dwcr = dwc.middleRows(r0, nr);
        nn::gemm(dwcr, dz.middleRows(r0, nr), false, actions.continuous, true, S(1), torso_.workspace(w));
      }
    });
    torso_.share_workspace_sizes();
  }

  /// Runs the network's forward and backward passes on `pool` (null: the calling thread);
  /// the same results either way (see nn::Mlp::set_pool).
  void set_pool(nn::ThreadPool* pool) { torso_.set_pool(pool); }
  nn::ThreadPool* pool() const { return torso_.pool(); }

  /// Inference mode for target networks and actors: forward keeps no state for backward.
  void set_training(bool training) { torso_.set_training(training); }
  bool training() const { return torso_.training(); }

  nn::Parameters<S>& params() { return params_; }
  const nn::Parameters<S>& params() const { return params_; }
  const QConfig& config() const { return cfg_; }
  Index observation_dims() const { return obs_dims_; }
  const ShapeOf<Space>& shape() const { return shape_; }

 private:
  // DynamicSpace's layer 0, in the same order of additions as the compile-time path above (so the
  // same bits): obs + each one-hot column + each a_i w_i, or, beyond fused_continuous_dims, the
  // sum of the first two written first and W_c a_c added by the GEMM (a + b = b + a exactly).
  template <class Wd, class Wc, class Output>
  void forward_dynamic(const ActionBatch<Space, S>& actions, int n, const Wd& wd, const Wc& wc, Output& output) {
    const Index m = actions.cols(), dc = shape_.continuous(), dd = shape_.discrete();
    auto gather = [&](Index c, auto& z) {
      z = obs_proj_.col(c / n);
      for (Index j = 0; j < dd; ++j) z += wd.col(shape_.offset(static_cast<std::size_t>(j)) + actions.discrete(j, c));
    };
    if (dc <= fused_continuous_dims) {
      // Up to 2 discrete dims, the compile-time path's one expression per column (a loop of
      // separate additions cost 5% of a tiny step); beyond, one addition at a time.
      const int fixed = dd <= 2 ? static_cast<int>(dd * (fused_continuous_dims + 1) + dc) : -1;
      torso_.forward_fused_first(
          params_, m,
          [&](Index c, auto& z) {
            if (!fixed_fill(fixed, std::make_integer_sequence<int, 3 * (fused_continuous_dims + 1)>{}, c, z, n, actions,
                            wd, wc)) {
              gather(c, z);
              for (Index i = 0; i < dc; ++i) z += actions.continuous(i, c) * wc.col(i);
            }
          },
          output);
    } else {
      auto gather_then_gemm = [&](Index c0, Index nc, auto&& z, nn::GemmWorkspace<S>& ws) {
        for (Index k = 0; k < nc; ++k) {
          auto zc = z.col(k);
          gather(c0 + k, zc);
        }
        nn::gemm(z, wc, false, actions.continuous.middleCols(c0, nc), false, S(1), ws);
      };
      torso_.forward_fused_first(
          params_, m, [](Index, auto&) {}, output, gather_then_gemm);
    }
  }

  // z = obs + the DD one-hot columns + the DC scaled columns, as one expression (the fold of the
  // compile-time path, so the same bits), for the case K = DD * (fused_continuous_dims + 1) + DC.
  template <int... K, class Z, class Wd, class Wc>
  bool fixed_fill(int which, std::integer_sequence<int, K...>, Index c, Z& z, int n,
                  const ActionBatch<Space, S>& actions, const Wd& wd, const Wc& wc) const {
    return (
        (which == K &&
         (fill_as<K / (fused_continuous_dims + 1), K % (fused_continuous_dims + 1)>(c, z, n, actions, wd, wc), true)) ||
        ...);
  }
  template <int DD, int DC, class Z, class Wd, class Wc>
  void fill_as(Index c, Z& z, int n, const ActionBatch<Space, S>& actions, const Wd& wd, const Wc& wc) const {
    [&]<std::size_t... J, std::size_t... I>(std::index_sequence<J...>, std::index_sequence<I...>) {
      z = ((obs_proj_.col(c / n) + ... + wd.col(shape_.offset(J) + actions.discrete(Index(J), c))) + ... +
           (actions.continuous(Index(I), c) * wc.col(Index(I))));
    }
    (std::make_index_sequence<static_cast<std::size_t>(DD)>{},
     std::make_index_sequence<static_cast<std::size_t>(DC)>{});
  }

  QConfig cfg_;
  [[no_unique_address]] ShapeOf<Space> shape_{};
  Index obs_dims_ = 0;
  nn::ParamLayout layout_;
  nn::Linear<S> wo_;
  Index wc_off_ = 0, wd_off_ = 0;
  nn::Mlp<S> torso_;
  nn::Linear<S> out_;
  nn::Parameters<S> params_;
  MatrixXT<S> obs_proj_, d_obs_proj_, q_;
};

}  // namespace hympo
