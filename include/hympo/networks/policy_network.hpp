/// @file policy_network.hpp
/// `PolicyNetwork<Space>`: an Mlp torso and one linear head whose rows are the Gaussian means,
/// the pre-activations of the standard deviations (sigma = softplus(x) + min_std) and the logits
/// of every categorical dimension. One GEMM serves all heads.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/field.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/mlp.hpp"
#include "hympo/nn/parameters.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

struct PolicyConfig {
  std::vector<Index> hidden{200, 200, 200};  ///< Hybrid MPO appendix: policy net 200-200-200
  bool layer_norm_first = true;              ///< appendix: layer norm + tanh on the first layer
  double init_std = 1.0;                     ///< sigma at initialisation, in action units
  double min_std = 1e-6;  ///< sigma = softplus(x) + min_std (appendix: "min variance zero"; 1e-6 keeps KLs finite)
  double head_init_scale = 1e-4;  ///< head weights ~ U(+-scale/sqrt(fan_in)): initial mean ~ 0
  /// Initial probabilities per discrete dimension (empty: uniform), e.g. {{0.05, 0.95}} for a
  /// 95% "repeat" prior. Each row must have the dimension's number of choices and sum to 1;
  /// an empty row leaves that dimension uniform.
  std::vector<std::vector<double>> initial_probs{};

  /// Each field's allowed values and meaning (core/field.hpp).
  static constexpr FieldRule rules[] = {
      {.name = "hidden",
       .lo = 1,
       .hi = 65536,
       .allowed = "at least one layer, each of [1, 65536] units",
       .meaning = "the policy torso's layer widths (paper: 200-200-200)"},
      {.name = "layer_norm_first",
       .lo = 0,
       .hi = 1,
       .allowed = "true or false",
       .meaning = "layer norm and tanh on the first layer, ELU after it (paper's appendix); false: ELU throughout"},
      {.name = "init_std",
       .lo = 0,
       .lo_open = true,
       .hi_open = true,
       .allowed = "(min_std, inf)",
       .meaning = "the Gaussian standard deviation at initialisation, in action units"},
      {.name = "min_std",
       .lo = 0,
       .hi_open = true,
       .allowed = "[0, inf)",
       .meaning = "sigma = softplus(x) + min_std (the paper's is 0; a small floor keeps KLs finite)"},
      {.name = "head_init_scale",
       .lo = 0,
       .hi_open = true,
       .allowed = "[0, inf)",
       .meaning = "the head's weights start as U(+-scale / sqrt(fan_in)), so the initial mean is about 0"},
      {.name = "initial_probs",
       .lo = 0,
       .hi = 1,
       .lo_open = true,
       .hi_open = true,
       .allowed =
           "one row per discrete dimension: empty for uniform, or its K probabilities, each in (0, 1), summing to 1",
       .meaning = "the categorical probabilities at initialisation, e.g. a 95% repeat prior for act-or-repeat; "
                  "empty: uniform"},
  };

  /// Throws ConfigError naming the first invalid field as `<prefix>.<field>`: the rules that
  /// do not depend on the action space (PolicyNetwork checks initial_probs against its space).
  /// AgentConfig::validate calls it with "AgentConfig.policy": each rule is written once, here.
  void validate(const std::string& prefix = "PolicyConfig") const {
    const detail::FieldCheck check(prefix, rules);
    check.each("hidden", hidden);
    check("min_std", min_std);
    check("init_std", init_std);
    if (!(init_std > min_std)) check.fail("init_std", init_std);
    check("head_init_scale", head_init_scale);
  }
};

template <ActionSpace Space, class S = Scalar>
class PolicyNetwork {
 public:
  using space = Space;
  static constexpr int Dc = Space::continuous_dims;  ///< Dynamic (-1) for DynamicSpace: use shape()
  static constexpr int Dd = Space::discrete_dims;
  static constexpr int L = Space::logits_dims;

  PolicyNetwork() = default;
  PolicyNetwork(Index observation_dims, const PolicyConfig& cfg)
      : PolicyNetwork(ShapeOf<Space>{}, observation_dims, cfg) {
    static_assert(!is_dynamic_space<Space>,
                  "PolicyNetwork<DynamicSpace>: give the shape (PolicyNetwork(shape, obs, cfg))");
  }
  /// DynamicSpace's constructor (a compile-time space checks that the shape is its own).
  PolicyNetwork(const ShapeOf<Space>& shape, Index observation_dims, const PolicyConfig& cfg)
      : cfg_(cfg), shape_(shape) {
    if (shape_.empty()) throw ConfigError("PolicyNetwork: the action space's shape has no dimension");
    validate(cfg, shape_);
    torso_ = nn::Mlp<S>(layout_, nn::MlpConfig{observation_dims, cfg.hidden, cfg.layer_norm_first, false});
    head_ = nn::Linear<S>(layout_, torso_.output(), head_rows());
    params_ = nn::Parameters<S>(layout_);
  }

  /// Rows of the head: means, std pre-activations, logits.
  Index head_rows() const { return 2 * shape_.continuous() + shape_.logits(); }
  const ShapeOf<Space>& shape() const { return shape_; }

  /// cfg.validate(prefix), then initial_probs against this space.
  static void validate(const PolicyConfig& cfg, const ShapeOf<Space>& shape = {},
                       const std::string& prefix = "PolicyConfig") {
    cfg.validate(prefix);
    check_initial_probs(cfg.initial_probs, prefix + ".initial_probs", shape);
  }

  /// Throws ConfigError naming `where` unless `probs` is empty or has one row per discrete
  /// dimension, each empty (uniform) or its dimension's probabilities, in (0, 1), summing to 1.
  static void check_initial_probs(const std::vector<std::vector<double>>& probs, const std::string& where,
                                  const ShapeOf<Space>& shape = {}) {
    if (probs.empty()) return;
    const std::size_t dims = static_cast<std::size_t>(shape.discrete());
    const std::string_view allowed = detail::find_rule(PolicyConfig::rules, "initial_probs")->allowed;
    if (probs.size() != dims)
      throw ConfigError(where + " has " + std::to_string(probs.size()) + " rows; the action space has " +
                        std::to_string(dims) + " discrete dimensions; allowed: " + std::string(allowed));
    for (std::size_t j = 0; j < probs.size(); ++j) {
      const auto& row = probs[j];
      const std::string at = where + "[" + std::to_string(j) + "]";
      if (row.empty()) continue;  // uniform
      if (row.size() != static_cast<std::size_t>(shape.choices(j)))
        throw ConfigError(at + " has " + std::to_string(row.size()) + " entries; dimension " + std::to_string(j) +
                          " has " + std::to_string(shape.choices(j)) + " choices");
      double sum = 0;
      for (double v : row) {
        if (!(v > 0 && v < 1))
          throw ConfigError(at + " holds " + detail::number_text(v) + ", which is invalid; allowed: (0, 1)");
        sum += v;
      }
      if (std::abs(sum - 1.0) > 1e-6)
        throw ConfigError(at + " sums to " + detail::number_text(sum) + "; it must sum to 1");
    }
  }

  /// Torso: fan-in uniform init; head: near-zero weights, bias = initial sigma and log-priors.
  void init(Rng& rng) {
    torso_.init(params_, rng);
    head_.init(params_, rng, cfg_.head_init_scale);
    auto b = head_.bias(params_.value);
    const S raw = static_cast<S>(gaussian::softplus_inverse(cfg_.init_std - cfg_.min_std));
    const Index dc = shape_.continuous();
    for (Index i = 0; i < dc; ++i) b(dc + i) = raw;
    for (std::size_t j = 0; j < static_cast<std::size_t>(shape_.discrete()); ++j)
      for (int q = 0; q < shape_.choices(j); ++q)
        b(2 * dc + shape_.offset(j) + q) =
            cfg_.initial_probs.empty() || cfg_.initial_probs[j].empty()
                ? S(0)
                : static_cast<S>(std::log(cfg_.initial_probs[j][static_cast<std::size_t>(q)]));
  }

  /// The policy at each column of `obs` (observation_dims x B) into `out` (resized to B).
  template <class Obs>
  void forward(const Obs& obs, HybridDistribution<Space, S>& out) {
    const MatrixXT<S>& h = torso_.forward(params_, obs);
    head_out_.resize(head_rows(), obs.cols());
    head_.forward_into(params_, h, head_out_, torso_.pool(), torso_.workspaces());
    torso_.share_workspace_sizes();
    if constexpr (is_dynamic_space<Space>) {
      if (!(out.shape() == shape_)) out.set_shape(shape_);
    }
    out.min_std = static_cast<S>(cfg_.min_std);
    out.resize(obs.cols());
    const Index dc = shape_.continuous(), l = shape_.logits();
    if (dc > 0) {
      out.mean = head_out_.topRows(dc);
      out.std_raw = head_out_.middleRows(dc, dc);
    }
    if (l > 0) out.logits = head_out_.bottomRows(l);
    out.update();
  }

  /// Backward from the gradients with respect to mean, std_raw and logits (grad.std is not
  /// read: chain it into grad.std_raw with chain_std_raw first). Adds to params().grad.
  template <class Obs>
  void backward(const Obs& obs, const DistributionGrad<Space, S>& grad) {
    head_grad_.resize(head_rows(), obs.cols());
    const Index dc = shape_.continuous(), l = shape_.logits();
    if (dc > 0) {
      head_grad_.topRows(dc) = grad.mean;
      head_grad_.middleRows(dc, dc) = grad.std_raw;
    }
    if (l > 0) head_grad_.bottomRows(l) = grad.logits;
    head_.backward(params_, torso_.output_value(), head_grad_, &torso_.output_grad(), torso_.pool(),
                   torso_.workspaces());
    torso_.backward(params_, obs, nullptr);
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
  /// The head (rows: means, std pre-activations, logits), e.g. to read its part of params().grad.
  const nn::Linear<S>& head() const { return head_; }
  const PolicyConfig& config() const { return cfg_; }
  Index observation_dims() const { return torso_.input(); }

 private:
  PolicyConfig cfg_;
  [[no_unique_address]] ShapeOf<Space> shape_{};
  nn::ParamLayout layout_;
  nn::Mlp<S> torso_;
  nn::Linear<S> head_;
  nn::Parameters<S> params_;
  MatrixXT<S> head_out_, head_grad_;
};

}  // namespace hympo
