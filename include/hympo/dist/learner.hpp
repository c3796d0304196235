/// @file learner.hpp
/// The learner rank (rank 0) of distributed training. It owns an ordinary Agent: the Learner,
/// the replay, the rate limiter, the observation statistics and the run state, so that its
/// periodic checkpoints are ordinary checkpoints (Agent::load reads them, `--resume` continues
/// the distributed run from them).
///
/// Each loop turn: take every message that arrived (chunks are decoded and checked; a corrupt
/// or inconsistent one is counted and dropped, never inserted, and an episode it belonged to
/// is dropped whole); insert the episodes that a chunk finished; acknowledge chunks while the
/// learner is not more than TrainOptions::actor_lead learner steps behind the
/// updates_per_step ratio (or cannot learn at all: warm-up, an empty replay, the
/// max_transition_use limit), which holds each actor within DistOptions::chunks_in_flight
/// chunks of the learner; take one learner step when one is owed; publish the policy every
/// actor_update_period learner steps to each actor whose previous snapshot has been taken;
/// evaluate, checkpoint and report as Agent::train does.
///
/// The end: every actor has spent its share of the env steps and said so, and the learner has
/// paid the learner steps owed. A callback's stop ends the run early. Either way the learner
/// then stops every actor and takes the messages still coming until each actor's last.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hympo/agent/agent.hpp"
#include "hympo/dist/actor.hpp"
#include "hympo/dist/message.hpp"
#include "hympo/dist/mpi.hpp"
#include "hympo/dist/options.hpp"
#include "hympo/dist/replicas.hpp"

namespace hympo::dist {

/// What the learner rank reports beyond the TrainResult.
struct LearnResult {
  TrainResult train;
  int actors = 0;
  std::int64_t chunks = 0;            ///< chunks received (dropped ones included)
  std::int64_t dropped_messages = 0;  ///< corrupt or inconsistent chunks
  std::int64_t lost_env_steps = 0;    ///< env steps of episodes dropped with such a chunk
  std::int64_t policy_lag_max = 0;    ///< learner steps between a chunk's policy and the learner's
  double policy_lag_mean = 0;
  std::string last_drop;  ///< why the latest chunk was dropped
  /// With several learners: every replica ended with the same policy and critic parameters,
  /// bit for bit (checked at the end of learn()).
  bool replicas_identical = true;
};

template <class Env, class... Callbacks>
LearnResult learn(MPI_Comm comm, Agent<Env>& agent, Env* eval_env, std::int64_t total_env_steps, const DistOptions& d,
                  Callbacks&&... callbacks) {
  using Space = typename Env::action_space;
  using Clock = std::chrono::steady_clock;
  d.validate();
  const int size = comm_size(comm), rank = comm_rank(comm), L = d.learners;
  if (rank >= L) throw ConfigError("hympo::dist::learn: rank " + std::to_string(rank) + " is an actor's");
  if (size <= L)
    throw ConfigError("hympo::dist: " + std::to_string(size) + " ranks leave no actor beside " + std::to_string(L) +
                      " learner(s)");
  auto& a = agent.core();
  // Each replica would keep the statistics of its own actors' observations and normalise its
  // batches with them: no longer one learner on an L times larger batch.
  if (L > 1 && a.normalizing())
    throw ConfigError("hympo::dist: DistOptions.learners = " + std::to_string(L) +
                      " with AgentConfig.normalize_observations: each replica would normalise with its own actors' "
                      "statistics; use one learner, or turn normalize_observations off");
  const TrainOptions& o = a.options;
  const bool lead_rank = rank == 0;  // evaluates, checkpoints, reports
  const RunPlan plan =
      broadcast_plan(comm, {a.run.env_steps, std::max<std::int64_t>(0, total_env_steps - a.run.env_steps)});
  LearnerGroup group(comm, L);
  std::optional<MeanReducer<Scalar>> reducer;
  struct Detach {  // the agent outlives the reducer
    Learner<Space, Scalar>& l;
    ~Detach() { l.set_gradient_reducer(nullptr); }
  } detach{a.learner};
  if (L > 1) {
    reducer.emplace(group.get());
    a.learner.set_gradient_reducer(&*reducer);
    for (int i = 0; i < rank; ++i) a.sample_rng = a.sample_rng.split();  // each replica its own batches
  }

  a.learner.set_threads(o.learner_threads, 0);
  std::optional<ProgressLine> progress;
  std::optional<CsvCurve> csv;
  if (lead_rank && o.progress_seconds > 0) progress.emplace(o.progress_seconds);
  if (lead_rank && !o.csv_path.empty()) csv.emplace(o.csv_path, /*append=*/a.run.env_steps > 0);
  LearnResult res;
  res.actors = size - L;
  TrainResult& r = res.train;
  LoopContext<Env> loop(a, lead_rank ? eval_env : nullptr, plan.remaining, r);
  OptionalCallback<ProgressLine> pl{progress ? &*progress : nullptr};
  OptionalCallback<CsvCurve> cc{csv ? &*csv : nullptr};
  HookSet<OptionalCallback<ProgressLine>, OptionalCallback<CsvCurve>, std::remove_reference_t<Callbacks>...> hooks(
      pl, cc, callbacks...);

  struct Peer {
    std::vector<Chunk<Space, Scalar>> staged;  // the open episode's chunks
    bool broken = false;                       // a chunk of the open episode was dropped
    std::int64_t next_sequence = 0, unacked = 0;
    bool done = false;
    Outbox params;
  };
  std::vector<Peer> peers(static_cast<std::size_t>(size));
  std::vector<int> mine;  // this learner's actor ranks
  for (int p = L; p < size; ++p)
    if (home_learner(p, L) == rank) mine.push_back(p);
  std::int64_t inserted = 0;  // env steps this learner inserted (all learners' on rank 0 with L > 1)
  const std::int64_t env0 = a.run.env_steps, learner0 = a.learner.steps();
  const std::int64_t e0 = std::max<std::int64_t>(env0, a.cfg.warmup_steps - 1);
  std::int64_t received = env0;  // env steps received (inserted or staged)
  double lag_sum = 0;
  std::int64_t lag_count = 0;  // chunks taken (the dropped ones have no trusted version)
  const double lead = static_cast<double>(o.actor_lead);
  auto owed = [&] {
    return a.cfg.updates_per_step * static_cast<double>(received - e0) -
           static_cast<double>(a.learner.steps() - learner0);
  };
  auto learnable = [&] {
    return received >= a.cfg.warmup_steps && a.replay.sequences() > 0 && a.limiter.can_sample(a.per_step());
  };
  auto publish = [&] {
    const std::string bytes =
        encode(a.learner.steps(), a.learner.policy().params(), a.normalizing() ? &a.norm : nullptr);
    for (int p : mine) {
      Peer& peer = peers[static_cast<std::size_t>(p)];
      if (!peer.done && peer.params.idle()) peer.params.send(comm, p, tag_params, bytes);
    }
  };
  auto drop_episode = [&](Peer& peer) {
    for (const auto& c : peer.staged) res.lost_env_steps += c.size();
    peer.staged.clear();
  };
  auto insert = [&](Peer& peer, ChunkEnd end, bool& stop) {
    const auto& first = peer.staged.front();
    a.replay.begin_episode(first.first_observation, first.first_mask);
    if (a.normalizing()) a.norm.update(first.first_observation);
    std::int64_t n = 0;
    for (const auto& c : peer.staged)
      for (std::int64_t i = 0; i < c.size(); ++i, ++n) {
        a.replay.add(c.actions[static_cast<std::size_t>(i)], c.rewards[static_cast<std::size_t>(i)],
                     c.discounts[static_cast<std::size_t>(i)], c.log_probs[static_cast<std::size_t>(i)],
                     c.next_observation(i), c.next_mask(i));
        if (a.normalizing()) a.norm.update(c.next_observation(i));
      }
    a.replay.end_episode();
    a.limiter.inserted(n);
    inserted += n;
    if (L == 1) a.run.env_steps += n;  // else summed over the learners each turn
    if (end == ChunkEnd::finished) {
      EpisodeInfo e;
      e.env_steps = a.run.env_steps;
      e.length = peer.staged.back().episode_length;
      e.episode_return = peer.staged.back().episode_return;
      stop = loop.episode_ended(e, hooks) || stop;
    }
    peer.staged.clear();
  };
  auto on_chunk = [&](int source, const std::string& bytes, bool& stop) {
    Peer& peer = peers[static_cast<std::size_t>(source)];
    ++peer.unacked;
    ++res.chunks;
    Chunk<Space, Scalar> c;
    try {
      c = decode_chunk<Space, Scalar>(bytes, a.spec.observation_dims, "chunk from rank " + std::to_string(source));
      if (c.rank != source)
        throw CheckpointError("chunk from rank " + std::to_string(source) + ": says it is rank " +
                              std::to_string(c.rank));
    } catch (const CheckpointError& e) {
      ++res.dropped_messages;
      res.last_drop = e.what();
      if (res.dropped_messages <= 3 || o.progress_seconds > 0)
        std::fprintf(stderr, "[hympo] dropped a message: %s\n", e.what());
      drop_episode(peer);
      peer.broken = true;  // until the next episode starts
      return;
    }
    const bool gap = c.sequence != peer.next_sequence;
    peer.next_sequence = c.sequence + 1;
    if (c.starts_episode) {
      drop_episode(peer);  // an episode whose end never arrived
      peer.broken = false;
    } else if (gap || peer.broken || peer.staged.empty()) {
      peer.broken = true;
      drop_episode(peer);
      res.lost_env_steps += c.size();
      return;
    }
    received += c.size();
    const double lag = static_cast<double>(std::max<std::int64_t>(0, a.learner.steps() - c.policy_version));
    res.policy_lag_max = std::max<std::int64_t>(res.policy_lag_max, static_cast<std::int64_t>(lag));
    lag_sum += lag;
    ++lag_count;
    const ChunkEnd end = c.end;
    peer.staged.push_back(std::move(c));
    if (end != ChunkEnd::open) insert(peer, end, stop);
  };
  auto status = [&] {
    RunStatus s = loop.status(a.run.env_steps);
    s.policy_lag_max = res.policy_lag_max;
    s.policy_lag_mean = lag_count > 0 ? lag_sum / static_cast<double>(lag_count) : 0.0;
    s.dropped_messages = res.dropped_messages;
    return s;
  };
  auto silent_actors = [&] {
    std::string names;
    for (int p : mine)
      if (!peers[static_cast<std::size_t>(p)].done) names += (names.empty() ? "" : ", ") + std::to_string(p);
    return names;
  };

  auto all_done = [&] {
    for (int p : mine)
      if (!peers[static_cast<std::size_t>(p)].done) return false;
    return true;
  };

  publish();
  bool stop = false;
  auto last_message = Clock::now(), last_warning = Clock::now();
  while (true) {
    bool busy = false;
    MPI_Status st;
    while (poll(comm, MPI_ANY_SOURCE, st)) {
      busy = true;
      last_message = Clock::now();
      const int src = st.MPI_SOURCE;
      if (st.MPI_TAG == tag_chunk) {
        on_chunk(src, recv_bytes(comm, st), stop);
      } else if (st.MPI_TAG == tag_done) {
        recv_count(comm, st);
        peers[static_cast<std::size_t>(src)].done = true;
        drop_episode(peers[static_cast<std::size_t>(src)]);
      } else {
        throw Error("hympo::dist: the learner received unexpected tag " + std::to_string(st.MPI_TAG) + " from rank " +
                    std::to_string(src));
      }
    }
    bool can_learn = owed() >= 1.0 && learnable(), finished = all_done();
    if (L > 1) {  // the replicas step together: only when every one can; stop when any stops
      int flags[3] = {can_learn ? 1 : 0, finished ? 1 : 0, stop ? 0 : 1};
      check_mpi(MPI_Allreduce(MPI_IN_PLACE, flags, 3, MPI_INT, MPI_MIN, group.get()), "MPI_Allreduce");
      std::int64_t total = inserted;
      check_mpi(MPI_Allreduce(MPI_IN_PLACE, &total, 1, MPI_INT64_T, MPI_SUM, group.get()), "MPI_Allreduce");
      can_learn = flags[0] == 1;
      finished = flags[1] == 1;
      stop = flags[2] == 0;
      a.run.env_steps = plan.start_env_steps + total;
    }
    const bool stop_now = stop;  // the same on every learner (a stop in this turn counts next turn)
    if (!learnable() || owed() <= lead * a.cfg.updates_per_step)
      for (int p : mine) {
        Peer& peer = peers[static_cast<std::size_t>(p)];
        if (peer.unacked > 0 && !peer.done) send_count(comm, p, tag_credit, peer.unacked);
        peer.unacked = 0;
      }
    if (can_learn && !stop_now) {
      busy = true;
      a.replay.sample(a.sample_rng, a.cfg.batch_size, a.batch);
      a.normalize_batch();
      a.limiter.sampled(a.per_step());
      stop = loop.learn(hooks) || stop;
      if (a.behaviour_due()) publish();
    }
    a.refresh_eval_statistics();
    if (lead_rank) {
      stop = loop.maybe_evaluate(a.run.env_steps, hooks) || stop;
      if (loop.checkpoint_due(a.run.env_steps)) loop.checkpoint(a.run.env_steps);
    }
    if (stop_now || (finished && !can_learn)) break;
    stop = hooks.status(status()) || stop;
    if (!busy) {
      const auto now = Clock::now();
      const double quiet = std::chrono::duration<double>(now - last_message).count();
      if (d.silence_timeout_s > 0 && quiet > d.silence_timeout_s)
        throw Error("hympo::dist: the learner received nothing for " + std::to_string(quiet) +
                    " s (DistOptions.silence_timeout_s); waiting for actor ranks " + silent_actors());
      if (quiet > d.silence_warning_s &&
          std::chrono::duration<double>(now - last_warning).count() > d.silence_warning_s) {
        std::fprintf(stderr, "[hympo] the learner has received nothing for %.0f s; waiting for actor ranks %s\n", quiet,
                     silent_actors().c_str());
        last_warning = now;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }
  // Stop every actor, then take what is still coming until each one's last message.
  for (int p : mine) send_count(comm, p, tag_stop, 0);
  while (!all_done()) {
    MPI_Status st;
    wait_for(comm, MPI_ANY_SOURCE, st);
    if (st.MPI_TAG == tag_done) {
      recv_count(comm, st);
      peers[static_cast<std::size_t>(st.MPI_SOURCE)].done = true;
    } else {
      recv_bytes(comm, st);  // a chunk sent before the actor saw the stop: not inserted
    }
  }
  for (int p : mine) peers[static_cast<std::size_t>(p)].params.wait_all();
  if (L > 1)
    res.replicas_identical = same_parameters(group.get(), a.learner.policy().params().value) &&
                             same_parameters(group.get(), a.learner.critic().params().value);
  r.stopped_by_callback = stop;
  res.policy_lag_mean = lag_count > 0 ? lag_sum / static_cast<double>(lag_count) : 0.0;
  loop.finish(hooks);
  return res;
}

}  // namespace hympo::dist
