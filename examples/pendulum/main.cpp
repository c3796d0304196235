// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum: Hybrid MPO on the classic pendulum swing-up (gym Pendulum-v1 dynamics).
//   --mode gears       (default) Continuous<1> torque command + Categorical<2> torque range
//   --mode continuous  Continuous<1> torque in [-2, 2]
// Solved is a mean return >= -200 over the evaluation episodes with the policy mode.
#include "../common/run.hpp"
#include "pendulum.hpp"

int main(int argc, char** argv) {
  return hympo_examples::guarded_main([&] {
    CLI::App app{"hympo_pendulum: Hybrid MPO pendulum swing-up (gym Pendulum-v1 dynamics)"};
    hympo_examples::Options o;
    o.threshold = -200;
    std::string mode = "gears";
    hympo_examples::add_common_options(app, o);
    app.add_option("--mode", mode, "action space: gears (hybrid) or continuous")
        ->check(CLI::IsMember({"gears", "continuous"}))
        ->capture_default_str();
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (o.quick && app.count("--steps") == 0) o.steps = 15000;
    hympo::AgentConfig base = hympo::AgentConfig::small();
    const hympo::AgentConfig cfg = hympo_examples::make_config(o, base);
    if (mode == "continuous") {
      pendulum::PendulumContinuous env, eval_env;
      return hympo_examples::run("pendulum", env, eval_env, cfg, o, {{"mode", mode}});
    }
    pendulum::PendulumGears env, eval_env;
    return hympo_examples::run("pendulum", env, eval_env, cfg, o, {{"mode", mode}});
  });
}
