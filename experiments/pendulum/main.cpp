// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum: Hybrid MPO on the classic pendulum swing-up (gym Pendulum-v1 dynamics).
//   --mode gears       (default) Continuous<1> torque command + Categorical<2> torque range
//   --mode continuous  Continuous<1> torque in [-2, 2]
//   --discretize K     the continuous pendulum through Discretize<..., K> (K in 3, 5, 11, 21, 61)
//   --act-or-repeat    any of the above through ActOrRepeat (95% repeat prior)
//   --record FILE      5 episodes of the trained policy's mode for the viewer (gears, continuous)
// Solved is a mean return >= -200 over the evaluation episodes with the policy mode.
#include "../common/cli.hpp"
#include "../common/report.hpp"
#include "train.hpp"

int main(int argc, char** argv) {
  return hympo_examples::guarded_main([&] {
    hympo_examples::Options o;
    o.threshold = -200;
    std::string mode = "gears";
    int bins = 0;
    bool act_or_repeat = false;
    std::string record;
    hympo_examples::Flags flags("hympo_pendulum: Hybrid MPO pendulum swing-up (gym Pendulum-v1 dynamics)", o);
    flags.option("--mode", mode, "action space: gears (hybrid) or continuous", {"gears", "continuous"})
        .option("--discretize", bins, "train the continuous pendulum with K torque bins (Discretize<..., K>)",
                {3, 5, 11, 21, 61})
        .flag("--act-or-repeat", act_or_repeat, "wrap the environment in ActOrRepeat (P(repeat) prior 0.95)")
        .option("--record", record,
                "after the final evaluation, write 5 episodes of the policy's mode to this file as a recording "
                "for the viewer (scripts/view FILE)");
    if (const int rc = flags.parse(argc, argv); rc >= 0) return rc;
    if (o.quick && !flags.given("--steps")) o.steps = 15000;
    hympo_examples::RunArgs args = hympo_examples::make_args(o, pendulum::config());
    args.record_path = record;
    hympo_examples::JsonFields extra;
    extra.add("mode", bins ? "discretize" : mode).add("act_or_repeat", act_or_repeat);
    if (bins) extra.add("bins", bins);
    if (bins) return pendulum::train_bins(bins, act_or_repeat, args, o, extra);
    if (mode == "continuous") return pendulum::train_continuous(act_or_repeat, args, o, extra);
    return pendulum::train_gears(act_or_repeat, args, o, extra);
  });
}
