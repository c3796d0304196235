/// @file train.hpp
/// Distributed training in one call, on every rank of `comm` (docs/design.md section 9):
///
///   MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // train() refuses less
///   auto make_env = [](int rank) { return MyEnv(/* rank's own simulator or robot */); };
///   auto out = hympo::dist::train<MyEnv>(MPI_COMM_WORLD, make_env, cfg, options, 30000, seed);
///   if (out.learner) { out.agent->evaluate(...); out.agent->export_policy("policy.hympo"); }
///   MPI_Finalize();
///
/// Rank 0 is the learner (learner.hpp), every other rank an actor (actor.hpp) stepping its
/// own `make_env(rank)`; with DistOptions::learners = L, ranks 0..L-1 are data-parallel
/// learner replicas (each built with the same seed: the same initial parameters; with
/// `resume_path` each loads the checkpoint) and rank 0 evaluates, checkpoints and reports. `total_env_steps` counts
/// every actor's steps, a resumed run's earlier ones included, as `--steps` does in one process. The learner rank gets
/// the Agent and the LearnResult (on rank 0 with env steps over all learners); the actors get their ActorResult when
/// the learner stops them.
///
/// With `resume_path` non-empty, the learner rank loads that
/// checkpoint (written by TrainOptions::checkpoint_every, an ordinary Agent checkpoint) and
/// the run continues from it; the actors draw new random streams. The checkpoint must be of
/// this environment (check_same_spec: name, observation size, bounds) and of `cfg` (every
/// learned field; an empty policy.initial_probs takes the checkpoint's), as in one process:
/// ConfigError names the difference. A run with several learners cannot be resumed with
/// several: the checkpoint holds rank 0's replay shard only, and each replica would start
/// from that one shard; resume with learners = 1 (ConfigError says so).
///
/// An exception on any rank is printed with the rank and ends the whole job (MPI_Abort): a
/// rank that cannot go on would otherwise leave the others waiting. Open MPI ends the job the
/// same way when a rank dies (a crash, a SIGKILL); the learner's last periodic checkpoint is
/// the recovery.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <utility>

#include "hympo/agent/agent.hpp"
#include "hympo/dist/actor.hpp"
#include "hympo/dist/learner.hpp"
#include "hympo/dist/mpi.hpp"
#include "hympo/dist/options.hpp"

namespace hympo::dist {

template <class Env>
struct TrainOutcome {
  bool learner = false;
  std::optional<Agent<Env>> agent;  ///< the learner rank's, after training
  LearnResult learn;                ///< the learner rank's
  ActorResult actor;                ///< an actor rank's
};

/// Runs `body`; an exception is printed naming the rank and aborts the job.
template <class F>
decltype(auto) or_abort(MPI_Comm comm, F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[hympo] rank %d: %s\n", comm_rank(comm), e.what());
    std::fflush(stderr);
    MPI_Abort(comm, 1);
  }
  std::terminate();  // MPI_Abort does not return
}

template <class Env, class MakeEnv, class... Callbacks>
TrainOutcome<Env> train(MPI_Comm comm, MakeEnv&& make_env, const AgentConfig& cfg, const TrainOptions& options,
                        std::int64_t total_env_steps, std::uint64_t seed, const DistOptions& d = {},
                        const std::string& resume_path = {}, Callbacks&&... callbacks) {
  return or_abort(comm, [&]() -> TrainOutcome<Env> {
    TrainOutcome<Env> out;
    check_thread_level();
    const int rank = comm_rank(comm);
    if (rank < d.learners) {
      out.learner = true;
      Env env = make_env(rank);
      if (resume_path.empty()) {
        out.agent.emplace(env.spec(), cfg, seed, options);
      } else {
        if (d.learners > 1)
          throw ConfigError("--resume " + resume_path + " with DistOptions.learners = " + std::to_string(d.learners) +
                            ": a checkpoint holds rank 0's replay shard only, so the other replicas' data would be "
                            "lost and every replica would sample the same shard; resume with learners = 1");
        out.agent.emplace(Agent<Env>::load(resume_path, options));
        check_same_spec(out.agent->spec(), env.spec(), "--resume " + resume_path + ": the environment");
        AgentConfig want = cfg;
        if (want.policy.initial_probs.empty()) want.policy.initial_probs = out.agent->config().policy.initial_probs;
        const std::string field = first_difference(out.agent->config(), want);
        if (!field.empty())
          throw ConfigError("--resume " + resume_path + ": was trained with another " + field +
                            " than the configuration given for this run");
      }
      Env* eval = rank == 0 && options.eval_every > 0 ? &env : nullptr;
      out.learn = learn(comm, *out.agent, eval, total_env_steps, d, callbacks...);
    } else {
      Env env = make_env(rank);
      out.actor = act(comm, env, cfg, seed, d);
    }
    return out;
  });
}

}  // namespace hympo::dist
