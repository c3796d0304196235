// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum: Hybrid MPO on the classic pendulum swing-up (gym Pendulum-v1 dynamics).
//   --mode gears       (default) Continuous<1> torque command + Categorical<2> torque range
//   --mode continuous  Continuous<1> torque in [-2, 2]
//   --discretize K     the continuous pendulum through Discretize<..., K> (K in 3, 5, 11, 21, 61)
//   --act-or-repeat    any of the above through ActOrRepeat (95% repeat prior)
//   --record FILE      5 episodes of the trained policy's mode for the viewer (gears, continuous)
//   --evaluate FILE    the evaluation protocol from a policy file (no training)
// Solved is a mean return >= -200 over the evaluation episodes with the policy mode. After
// training, 100 protocol episodes of the policy mode (protocol_return); with --out the policy
// is exported as <out>/pendulum_<variant>_seed<k>.policy, the variant being gears, continuous
// or binsK, with "-repeat" for act-or-repeat.
#include <filesystem>
#include <regex>

#include "../common/cli.hpp"
#include "../common/report.hpp"
#include "train.hpp"

namespace {
std::string variant_name(const std::string& mode, int bins, bool repeat) {
  return (bins ? "bins" + std::to_string(bins) : mode) + (repeat ? "-repeat" : "");
}

// --evaluate FILE named pendulum_<variant>[_<budget>]_seed<k>.policy: the variant's flags and
// the seed, where the command line does not give them.
void read_name(const std::string& file, hympo_examples::Flags& flags, hympo_examples::Options& o, std::string& mode,
               int& bins, bool& repeat) {
  static const std::regex pattern(
      R"(pendulum_(gears|continuous|bins(3|5|11|21|61))(-repeat)?(_[A-Za-z0-9]+)*_seed(\d+))");
  std::smatch m;
  const std::string stem = std::filesystem::path(file).stem().string();
  if (!std::regex_match(stem, m, pattern)) {
    if (!flags.given("--seed"))
      throw hympo::ConfigError(
          "--evaluate " + file +
          ": the name is not pendulum_<variant>_seed<k>.policy; give --seed and the variant's flags "
          "(--mode, --discretize, --act-or-repeat)");
    return;
  }
  const bool space_given = flags.given("--mode") || flags.given("--discretize") || flags.given("--act-or-repeat");
  if (!space_given) {
    mode = m[2].matched ? "continuous" : m[1].str();
    bins = m[2].matched ? std::stoi(m[2].str()) : 0;
    repeat = m[3].matched;
  }
  if (!flags.given("--seed")) o.seed = std::stoull(m[5].str());
}
}  // namespace

int main(int argc, char** argv) {
  return hympo_examples::guarded_main([&] {
    hympo_examples::Options o;
    o.threshold = -200;
    std::string mode = "gears";
    int bins = 0;
    pendulum::Job job;
    std::string record;
    hympo_examples::Flags flags("hympo_pendulum: Hybrid MPO pendulum swing-up (gym Pendulum-v1 dynamics)", o);
    flags.option("--mode", mode, "action space: gears (hybrid) or continuous", {"gears", "continuous"})
        .option("--discretize", bins, "train the continuous pendulum with K torque bins (Discretize<..., K>)",
                {3, 5, 11, 21, 61})
        .flag("--act-or-repeat", job.act_or_repeat, "wrap the environment in ActOrRepeat (P(repeat) prior 0.95)")
        .option("--record", record,
                "after the final evaluation, write 5 episodes of the policy's mode to this file as a recording "
                "for the viewer (scripts/view FILE)")
        .option("--protocol-episodes,--episodes", job.protocol_episodes,
                "episodes of the evaluation protocol (policy mode) after training and in --evaluate")
        .option("--evaluate", job.evaluate,
                "run the evaluation protocol from this policy file (pendulum_<variant>_seed<k>.policy, as --out "
                "exports it; --mode, --discretize, --act-or-repeat and --seed override the name) and exit: no "
                "training");
    if (const int rc = flags.parse(argc, argv); rc >= 0) return rc;
    if (job.protocol_episodes < 1) throw hympo::ConfigError("--protocol-episodes must be at least 1");
    if (!job.evaluate.empty()) read_name(job.evaluate, flags, o, mode, bins, job.act_or_repeat);
    if (o.quick && !flags.given("--steps")) o.steps = 15000;
    job.variant = variant_name(mode, bins, job.act_or_repeat);
    hympo_examples::RunArgs args = hympo_examples::make_args(o, pendulum::config());
    args.record_path = record;
    args.protocol_episodes = job.protocol_episodes;
    if (!o.out.empty())
      args.policy_path =
          (std::filesystem::path(o.out) / ("pendulum_" + job.variant + "_seed" + std::to_string(o.seed) + ".policy"))
              .string();
    hympo_examples::JsonFields extra;
    extra.add("mode", bins ? "discretize" : mode).add("act_or_repeat", job.act_or_repeat);
    if (bins) extra.add("bins", bins);
    extra.add("variant", job.variant);
    if (bins) return pendulum::train_bins(bins, job, args, o, extra);
    if (mode == "continuous") return pendulum::train_continuous(job, args, o, extra);
    return pendulum::train_gears(job, args, o, extra);
  });
}
