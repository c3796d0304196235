/// @file mlp.hpp
/// `Mlp`: the paper's torso. Layer 0 is Linear -> LayerNorm -> tanh, later layers Linear -> ELU
/// (Hybrid MPO appendix, table of hyperparameters). Batches are column-major, one sample per
/// column. All buffers are sized on the first call at a batch size; later calls at that size
/// allocate nothing.
///
/// A network whose first layer is special (the Q-network splits it into observation and action
/// parts) builds the Mlp with `external_first = true`, writes the first layer's pre-activation
/// column by column through forward_fused_first() and gets its gradient back from
/// backward_to_first().
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/nn/activations.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/layer_norm.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/parameters.hpp"

namespace hympo::nn {

struct MlpConfig {
  Index input = 0;             ///< input features
  std::vector<Index> hidden{};  ///< width of each layer (at least one)
  bool layer_norm_first = true;  ///< Linear -> LayerNorm -> tanh on layer 0 (else ELU like the rest)
  bool external_first = false;   ///< layer 0's linear map is computed by the owner (see file comment)
};

template <class S>
class Mlp {
 public:
  Mlp() = default;
  Mlp(ParamLayout& layout, const MlpConfig& cfg) : cfg_(cfg) {
    if (cfg.hidden.empty()) throw ConfigError("MlpConfig::hidden: needs at least one layer, got none");
    for (Index h : cfg.hidden)
      if (h <= 0) throw ConfigError("MlpConfig::hidden: every width must be >= 1, got " + std::to_string(h));
    if (!cfg.external_first && cfg.input <= 0)
      throw ConfigError("MlpConfig::input: must be >= 1, got " + std::to_string(cfg.input));
    Index in = cfg.input;
    for (std::size_t l = 0; l < cfg.hidden.size(); ++l) {
      if (l == 0 && cfg.external_first) {
        linear_.emplace_back();  // placeholder: the owner holds layer 0's weights
      } else {
        linear_.emplace_back(layout, in, cfg.hidden[l]);
      }
      if (l == 0 && cfg.layer_norm_first) norm_ = LayerNorm<S>(layout, cfg.hidden[0]);
      in = cfg.hidden[l];
    }
    h_.resize(cfg.hidden.size());
    dh_.resize(cfg.hidden.size());
  }

  Index input() const { return cfg_.input; }
  Index output() const { return cfg_.hidden.back(); }
  std::size_t layers() const { return cfg_.hidden.size(); }
  const MlpConfig& config() const { return cfg_; }

  void init(Parameters<S>& p, Rng& rng) const {
    for (std::size_t l = 0; l < linear_.size(); ++l)
      if (!(l == 0 && cfg_.external_first)) linear_[l].init(p, rng);
    if (cfg_.layer_norm_first) norm_.init(p);
  }

  /// Full forward pass; returns the last layer's output (valid until the next call).
  template <class X>
  const MatrixXT<S>& forward(const Parameters<S>& p, const X& x) {
    eigen_assert(!cfg_.external_first);
    linear_[0].forward(p, x, z0_, ws_);
    return forward_from_first(p);
  }

  /// Forward from layer 0's pre-activation, already computed into the layer-0 buffer.
  const MatrixXT<S>& forward_from_first(const Parameters<S>& p) {
    return forward_fused_first(p, z0_.cols(), [](Index, auto&) {});
  }

  /// Forward where the owner writes layer 0's pre-activation one column at a time:
  /// fill(c, column) is called for each column c < m, and the column is normalised and
  /// activated right away, while it is in cache (one pass over the widest activations instead
  /// of one per operation).
  template <class Fill>
  const MatrixXT<S>& forward_fused_first(const Parameters<S>& p, Index m, Fill&& fill) {
    z0_.resize(cfg_.hidden[0], m);
    h_[0].resize(cfg_.hidden[0], m);
    if (cfg_.layer_norm_first) inv_std_.resize(m);
    for (Index c = 0; c < m; ++c) {
      auto z = z0_.col(c);
      auto h = h_[0].col(c);
      fill(c, z);
      if (cfg_.layer_norm_first) {
        if (training_) inv_std_(c) = norm_.template forward_column<true, true>(p, z, h);  // z becomes x_hat
        else norm_.template forward_column<true, false>(p, z, h);  // inference: nothing kept for backward
      } else {
        h = z;
        Elu::forward(h);
      }
    }
    for (std::size_t l = 1; l < linear_.size(); ++l) {
      linear_[l].forward(p, h_[l - 1], h_[l], ws_);
      Elu::forward(h_[l]);
    }
    return h_.back();
  }

  const MatrixXT<S>& output_value() const { return h_.back(); }

  /// Buffer for dL/d(output) (output x M): fill it, then call backward().
  MatrixXT<S>& output_grad() {
    dh_.back().resize(output(), h_.back().cols());
    return dh_.back();
  }

  /// Backward from output_grad(); adds parameter gradients to p.grad. When dx is non-null,
  /// writes dL/dx into it. Needs the forward's input x again.
  template <class X>
  void backward(Parameters<S>& p, const X& x, MatrixXT<S>* dx) {
    eigen_assert(!cfg_.external_first);
    const MatrixXT<S>& dz0 = backward_to_first(p);
    linear_[0].backward(p, x, dz0, dx, ws_);
  }

  /// Backward down to layer 0's pre-activation; returns dL/dz0 (width0 x M). Adds the gradients
  /// of every parameter the Mlp owns. Each layer has its own gradient buffer, so no buffer
  /// changes size between calls.
  const MatrixXT<S>& backward_to_first(Parameters<S>& p) {
    if (!training_)
      throw Error("Mlp::backward: the network is in inference mode (its forward kept no LayerNorm state); "
                  "call set_training(true) before a forward that will be back-propagated");
    for (std::size_t l = linear_.size() - 1; l >= 1; --l) {
      Elu::backward(h_[l], dh_[l]);
      linear_[l].backward(p, h_[l - 1], dh_[l], &dh_[l - 1], ws_);
    }
    if (cfg_.layer_norm_first) {
      Tanh::backward(h_[0], dh_[0]);
      norm_.backward(p, z0_, inv_std_, dh_[0]);
    } else {
      Elu::backward(h_[0], dh_[0]);
    }
    return dh_[0];
  }

  GemmWorkspace<S>& workspace() { return ws_; }

  /// Inference mode (false) skips what only backward needs (the first layer's normalised
  /// input); target networks and actors use it. Default: training.
  void set_training(bool training) { training_ = training; }
  bool training() const { return training_; }

 private:
  MlpConfig cfg_;
  std::vector<Linear<S>> linear_;
  LayerNorm<S> norm_;
  std::vector<MatrixXT<S>> h_;
  std::vector<MatrixXT<S>> dh_;
  MatrixXT<S> z0_;
  RowVectorXT<S> inv_std_;
  GemmWorkspace<S> ws_;
  bool training_ = true;
};

}  // namespace hympo::nn
