// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum: Hybrid MPO on the classic pendulum swing-up (gym Pendulum-v1 dynamics).
//   --mode gears       (default) Continuous<1> torque command + Categorical<2> torque range
//   --mode continuous  Continuous<1> torque in [-2, 2]
//   --discretize K     the continuous pendulum through Discretize<..., K> (K in 3, 5, 11, 21, 61)
//   --act-or-repeat    any of the above through ActOrRepeat (95% repeat prior)
// Solved is a mean return >= -200 over the evaluation episodes with the policy mode.
#include "../common/run.hpp"
#include "pendulum.hpp"

namespace {

template <class Env>
int train(Env env, bool act_or_repeat, const hympo_examples::RunArgs& args, const hympo_examples::Options& o,
          const nlohmann::json& extra) {
  if (act_or_repeat) {
    hympo::ActOrRepeat<Env> a(env), b(env);
    return hympo_examples::run("pendulum", a, b, args, o, extra);
  }
  Env eval_env = env;
  return hympo_examples::run("pendulum", env, eval_env, args, o, extra);
}

}  // namespace

int main(int argc, char** argv) {
  return hympo_examples::guarded_main([&] {
    CLI::App app{"hympo_pendulum: Hybrid MPO pendulum swing-up (gym Pendulum-v1 dynamics)"};
    hympo_examples::Options o;
    o.threshold = -200;
    std::string mode = "gears";
    int bins = 0;
    bool act_or_repeat = false;
    hympo_examples::add_common_options(app, o);
    app.add_option("--mode", mode, "action space: gears (hybrid) or continuous")
        ->check(CLI::IsMember({"gears", "continuous"}))
        ->capture_default_str();
    app.add_option("--discretize", bins, "train the continuous pendulum with K torque bins (Discretize<..., K>)")
        ->check(CLI::IsMember({3, 5, 11, 21, 61}));
    app.add_flag("--act-or-repeat", act_or_repeat, "wrap the environment in ActOrRepeat (P(repeat) prior 0.95)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (o.quick && app.count("--steps") == 0) o.steps = 15000;
    hympo_examples::check_common_options(o);
    if (!o.out.empty()) std::filesystem::create_directories(o.out);
    const hympo_examples::RunArgs cfg = hympo_examples::make_args(o, hympo::AgentConfig::small());
    nlohmann::json extra{{"mode", bins ? "discretize" : mode}, {"act_or_repeat", act_or_repeat}};
    if (bins) extra["bins"] = bins;
    using pendulum::PendulumContinuous;
    switch (bins) {
      case 3: return train(hympo::Discretize<PendulumContinuous, 3>{PendulumContinuous{}}, act_or_repeat, cfg, o, extra);
      case 5: return train(hympo::Discretize<PendulumContinuous, 5>{PendulumContinuous{}}, act_or_repeat, cfg, o, extra);
      case 11: return train(hympo::Discretize<PendulumContinuous, 11>{PendulumContinuous{}}, act_or_repeat, cfg, o, extra);
      case 21: return train(hympo::Discretize<PendulumContinuous, 21>{PendulumContinuous{}}, act_or_repeat, cfg, o, extra);
      case 61: return train(hympo::Discretize<PendulumContinuous, 61>{PendulumContinuous{}}, act_or_repeat, cfg, o, extra);
      default: break;
    }
    if (mode == "continuous") return train(PendulumContinuous{}, act_or_repeat, cfg, o, extra);
    return train(pendulum::PendulumGears{}, act_or_repeat, cfg, o, extra);
  });
}
