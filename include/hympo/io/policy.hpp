/// @file policy.hpp
/// Deployment: a trained policy as a small file (`save_policy`, `Agent::export_policy`) and
/// `PolicyRunner<Space>`, which loads it and acts with no training code:
///
///   auto runner = hympo::PolicyRunner<MyEnv::action_space>::load("policy.hympo");
///   const auto& a = runner.act(observation);           // mode: Gaussian mean, categorical argmax
///   const auto& b = runner.sample(observation, rng);   // a draw from the policy
///
/// The file is the sealed container of binary.hpp (magic, format version, kind "policy",
/// byte-order mark, size, FNV-1a checksum) holding the action-space signature, the scalar
/// size, the environment's spec (observation size, action bounds, name), the network's shape
/// (hidden sizes, layer norm, min std) and its parameters: for the paper's 200-200-200 policy
/// on a 4-d observation about 340 kB; no optimiser state, no critic, no replay. Format 2 adds
/// the observation normalizer the agent trained with (if any), applied frozen by the runner;
/// format-1 files (none) still load.
///
/// act() and sample() allocate nothing: every buffer is sized (and the network run once) when
/// the runner is made. Both check the observation's size and that it is finite: a NaN sensor
/// value raises EnvironmentError instead of producing a command.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/networks/policy_network.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/normalizer.hpp"
#include "hympo/spaces/spec.hpp"

namespace hympo {

namespace io {

/// The policy file's payload (sealed by the caller); `norm`: the observation normalizer the
/// policy expects its input through, or nullptr. `version` 1 writes the old layout (no
/// normalizer; for compatibility tests).
template <ActionSpace Space, class S>
std::string policy_payload(const PolicyNetwork<Space, S>& policy, const SpaceSpec& spec,
                           const ObservationNormalizer* norm = nullptr, std::uint32_t version = 2) {
  Writer w;
  w.str(policy.shape().signature());  // DynamicSpace: its shape, read back at load
  w.put<std::uint32_t>(sizeof(S));
  const PolicyConfig& c = policy.config();
  put_space_spec(w, spec);
  detail::put_value(w, c.initial_probs);  // the categorical prior the policy started from (informational)
  detail::put_value(w, c.hidden);
  detail::put_value(w, c.layer_norm_first);
  detail::put_value(w, c.min_std);
  w.matrix(policy.params().value);
  if (version >= 2) {
    w.put<std::uint8_t>(norm ? 1 : 0);
    if (norm) norm->save_state(w);
  }
  return std::move(w.data());
}

/// Writes `policy` for `spec` to `path` atomically (an existing file is replaced only by a
/// complete new one). Throws IoError.
template <ActionSpace Space, class S>
void save_policy(const std::string& path, const PolicyNetwork<Space, S>& policy, const SpaceSpec& spec,
                 const ObservationNormalizer* norm = nullptr) {
  atomic_write(path, seal(Kind::policy, policy_payload(policy, spec, norm)));
}

}  // namespace io

template <ActionSpace Space, class S = Scalar>
class PolicyRunner {
 public:
  using space = Space;
  using action_type = Action<Space, S>;

  /// Loads a policy file. Throws IoError (unreadable) or CheckpointError (truncated, corrupt,
  /// another format version, a checkpoint instead of a policy, another action space or scalar
  /// type), naming the file.
  static PolicyRunner load(const std::string& path) { return from_bytes(io::read_file(path), path); }
  // (from_bytes checks that the file holds enough bytes for the network it describes before
  // building it, so a corrupt shape cannot ask for unbounded memory.)

  /// As load(), from the file's bytes; `name` is used in error messages.
  static PolicyRunner from_bytes(std::string_view file, const std::string& name) {
    std::uint32_t version = 0;
    io::Reader r(io::unseal(file, io::Kind::policy, name, &version), "policy " + name);
    const std::string sig = r.str("action space signature", 1 << 20);
    SpaceShape file_shape;
    try {
      file_shape = SpaceShape::parse(sig);
    } catch (const ConfigError& e) {
      r.fail(e.what());
    }
    if constexpr (!is_dynamic_space<Space>) {
      if (sig != space_signature<Space>())
        r.fail("was written for action space \"" + sig + "\", this runner's is \"" + space_signature<Space>() + "\"");
    }
    if (r.template get<std::uint32_t>("scalar size") != sizeof(S)) r.fail("was written with another scalar type");
    SpaceSpec spec;
    io::get_space_spec(r, spec);
    if (file_shape.continuous() != spec.action_low.size())
      r.fail("declares action space \"" + sig + "\" and " + std::to_string(spec.action_low.size()) +
             " continuous action bounds");
    if constexpr (is_dynamic_space<Space>)
      spec.action_choices.assign(file_shape.choice_list().begin(), file_shape.choice_list().end());
    std::vector<std::vector<double>> prior;
    io::detail::get_value(r, prior, "initial probabilities");
    try {
      validate_spec<Space>(spec);
    } catch (const ConfigError& e) {
      r.fail(std::string("holds an invalid spec: ") + e.what());
    }
    PolicyConfig cfg;
    io::detail::get_value(r, cfg.hidden, "hidden sizes");
    io::detail::get_value(r, cfg.layer_norm_first, "layer norm flag");
    io::detail::get_value(r, cfg.min_std, "min std");
    for (Index h : cfg.hidden)
      if (h < 1 || h > (1 << 16)) r.fail("holds an impossible hidden size " + std::to_string(h));
    if (!(cfg.min_std >= 0) || !std::isfinite(cfg.min_std)) r.fail("holds an invalid min std");
    cfg.init_std = cfg.min_std + 1;  // unused at inference; keeps validate() content
    r.need(sizeof(S) * io::network_weights(static_cast<double>(spec.observation_dims), file_shape.continuous(),
                                           file_shape.logits(), cfg.hidden)
                           .policy,
           "the policy network's parameters");
    PolicyRunner p(std::move(spec), cfg);
    r.matrix(p.net_.params().value, "policy parameters");
    if (version >= 2) {
      const auto has = r.template get<std::uint8_t>("normalizer flag");
      if (has > 1) r.fail("holds an invalid normalizer flag");
      if (has == 1) {
        p.norm_ = ObservationNormalizer(p.spec_.observation_dims, 1.0);
        p.norm_.load_state(r);
        p.normalizing_ = true;
      }
    }
    r.expect_end();
    if (!p.net_.params().value.allFinite()) r.fail("holds non-finite parameters");
    p.warm_up();
    return p;
  }

  /// A runner around a network (copied), e.g. straight from a Learner in the same process;
  /// `norm`: the observation normalizer it was trained with (copied, frozen), or nullptr.
  PolicyRunner(const PolicyNetwork<Space, S>& net, SpaceSpec spec, const ObservationNormalizer* norm = nullptr)
      : spec_(std::move(spec)), net_(net) {
    if constexpr (is_dynamic_space<Space>) {  // a spec without choices takes the network's
      if (spec_.action_choices.empty())
        spec_.action_choices.assign(net_.shape().choice_list().begin(), net_.shape().choice_list().end());
    }
    validate_spec<Space>(spec_);
    if constexpr (is_dynamic_space<Space>) {
      if (!(space_shape<Space>(spec_) == net_.shape()))
        throw DimensionError("PolicyRunner: the spec's action space " + space_shape<Space>(spec_).signature() +
                             " is not the network's, " + net_.shape().signature());
    }
    init_buffers();
    if (norm) {
      hympo::detail::check_dim("PolicyRunner", "normalizer (size)", norm->dims(), spec_.observation_dims);
      norm_ = *norm;
      normalizing_ = true;
    }
    net_.set_training(false);
    warm_up();
  }

  const SpaceSpec& spec() const { return spec_; }
  /// The action space's sizes.
  const ShapeOf<Space>& shape() const { return net_.shape(); }
  /// The frozen observation normalizer, when the policy was trained with one.
  const ObservationNormalizer* normalizer() const { return normalizing_ ? &norm_ : nullptr; }
  Index observation_dims() const { return spec_.observation_dims; }

  /// The policy mode (Gaussian mean, argmax of each categorical), clipped to the action bounds.
  /// The reference stays valid until the next call.
  template <class Obs>
  const action_type& act(const Obs& observation) {
    forward(observation);
    dist_.mode(batch_);
    return finish();
  }
  /// The mode among the choices `mask` allows at this state (one entry per logit: every
  /// categorical dimension's choices in order, 1 valid, 0 invalid), e.g. no high gear at low
  /// speed. Throws DimensionError for a mask of another size, EnvironmentError when a dimension
  /// has no valid choice.
  template <class Obs, class Mask>
  const action_type& act(const Obs& observation, const Mask& mask) {
    forward(observation);
    dist_.mask(mask, "PolicyRunner::act");
    dist_.mode(batch_);
    return finish();
  }

  /// One action drawn from the policy with `rng`, clipped to the action bounds.
  template <class Obs>
  const action_type& sample(const Obs& observation, Rng& rng) {
    forward(observation);
    dist_.sample(rng, 1, batch_);
    return finish();
  }
  /// One action drawn among the choices `mask` allows (as act(observation, mask)).
  template <class Obs, class Mask>
  const action_type& sample(const Obs& observation, Rng& rng, const Mask& mask) {
    forward(observation);
    dist_.mask(mask, "PolicyRunner::sample");
    dist_.sample(rng, 1, batch_);
    return finish();
  }

 private:
  PolicyRunner(SpaceSpec spec, const PolicyConfig& cfg)
      : spec_(std::move(spec)), net_(space_shape<Space>(spec_), spec_.observation_dims, cfg) {
    net_.set_training(false);
    init_buffers();
  }
  void init_buffers() {
    dist_.set_shape(net_.shape());
    batch_.set_shape(net_.shape());
    if constexpr (is_dynamic_space<Space>) out_ = action_type(net_.shape());
  }

  void warm_up() {
    obs_.setZero(spec_.observation_dims, 1);
    net_.forward(obs_, dist_);
    dist_.mode(batch_);
  }

  template <class Obs>
  void forward(const Obs& observation) {
    load_observation(spec_, "PolicyRunner", observation, obs_);
    if (normalizing_) norm_.apply(obs_);
    net_.forward(obs_, dist_);
    dist_.check_logits(spec_.name, "PolicyRunner");
  }

  const action_type& finish() {
    batch_.get(0, out_);
    clip_to_bounds(spec_, out_, "PolicyRunner");
    return out_;
  }

  SpaceSpec spec_;
  PolicyNetwork<Space, S> net_;
  ObservationNormalizer norm_;
  bool normalizing_ = false;
  MatrixXT<S> obs_;
  HybridDistribution<Space, S> dist_;
  ActionBatch<Space, S> batch_;
  action_type out_;
};

}  // namespace hympo
