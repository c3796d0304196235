// SPDX-License-Identifier: Apache-2.0
// hympo_furuta: the paper's Furuta pendulum experiments (section 5.3.1 and the appendix's
// "Furuta Pendulum" figures): plain MPO against Hybrid MPO with the act-or-repeat meta action
// (95% initial repeat prior) on the sparse balance-in-back, sparse balance-in-front and shaped
// tasks, on the ODE model of furuta.hpp.
//
//   hympo_furuta --task furuta-sparse-back --seeds 1,2,3 --steps 300000 --jobs 2
//   hympo_furuta --quick     (shaped task, both agents, seed 1, 20k steps: a few minutes)
//
// Variants: continuous (MPO on the velocity set-point), repeat (ActOrRepeat<Furuta>).
// Group: comparison = both. Writes the sweep driver's files (curves, PNG, results.md, JSON).
//
// After training each run plays the protocol: --protocol-episodes (100) episodes of the policy
// mode from the seed's own stream (protocol_return). --evaluate FILE runs it from a policy file
// (task, variant and seed from a name <task>_<variant>_seed<k>.policy, or the flags); --record
// FILE writes its first 5 episodes for the viewer (tasks/ode/furuta_recording.hpp).
//
//   hympo_furuta --evaluate out/furuta/furuta-shaped/runs/repeat_seed1.policy --task furuta-shaped --record f.json
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tasks/ode/furuta.hpp>
#include <tasks/ode/furuta_recording.hpp>
#include "common/protocol.hpp"
#include "common/sweep.hpp"

namespace {

furuta::Task task_of(const std::string& name) {
  if (name == "furuta-sparse-back") return furuta::Task::sparse_back;
  if (name == "furuta-sparse-front") return furuta::Task::sparse_front;
  if (name == "furuta-shaped") return furuta::Task::shaped;
  throw hympo::ConfigError("hympo_furuta: unknown task \"" + name + "\"");
}

std::vector<std::string> expand(const std::string&, const std::vector<std::string>& names) {
  std::vector<std::string> v;
  for (const auto& n : names) {
    if (n == "comparison") {
      v.push_back("continuous");
      v.push_back("repeat");
    } else {
      v.push_back(n);
    }
  }
  return v;
}

std::uint64_t protocol_seed(std::uint64_t seed) { return 7907 * seed + 53; }

// The variant's environment, handed to f (training and --evaluate share it).
template <class F>
auto with_env(const std::string& task, const std::string& variant, F f) {
  const furuta::Furuta env(task_of(task));
  if (variant == "continuous") return f(env);
  if (variant == "repeat") return f(hympo::ActOrRepeat<furuta::Furuta>{env});
  throw hympo::ConfigError("hympo_furuta: variant \"" + variant + "\" is not continuous or repeat");
}

hympo_examples::RunResult dispatch(const hympo_examples::RunArgs& a) {
  return with_env(a.task, a.variant, [&a](auto env) {
    using Env = decltype(env);
    return hympo_examples::run_with_protocol(std::move(env), a, protocol_seed(a.seed), [](const std::string& path) {
      return furuta::FurutaRecorder<Env>(path, 5);
    });
  });
}

std::map<std::string, double> evaluate(const std::string& file, const std::string& task, const std::string& variant,
                                       std::uint64_t seed, int episodes, const std::string& record) {
  return with_env(task, variant, [&](auto env) {
    using Env = decltype(env);
    return hympo_examples::evaluate_with_protocol(std::move(env), file, protocol_seed(seed), episodes,
                                                  furuta::FurutaRecorder<Env>(record, 5));
  });
}

}  // namespace

int main(int argc, char** argv) {
  hympo_examples::SweepSpec spec;
  spec.program = "hympo_furuta";
  spec.description = "MPO vs Hybrid MPO with act-or-repeat on the Furuta pendulum (ODE)";
  spec.tasks = {"furuta-sparse-back", "furuta-sparse-front", "furuta-shaped"};
  spec.default_out = "out/furuta";
  spec.default_steps = 300000;
  spec.default_eval_every = 10000;
  spec.quick_help = "shaped task, continuous vs repeat, seed 1, 20k steps (a few minutes)";
  spec.quick_task = "furuta-shaped";
  spec.base.warmup_steps = 2000;
  spec.expand = expand;
  spec.evaluate = evaluate;
  spec.can_record = true;
  spec.has_protocol = true;
  spec.task_in_policy_name = true;
  spec.variants_of = [](const std::string&) { return std::vector<std::string>{"continuous", "repeat"}; };
  spec.dispatch = dispatch;
  spec.group_of = [](const std::string&) { return std::string("comparison"); };
  spec.before_threads = [] { ode_support::init(); };
  return hympo_examples::run_sweep(argc, argv, spec);
}
