/// @file actor.hpp
/// An actor rank of distributed training: the same acting step as in one process
/// (agent/actor.hpp: lazy resets, the sample and its log-prob, clipping, the checks of what
/// the environment returns, aborted episodes), with its steps collected into chunks that go
/// to its learner rank (rank 0, or with DistOptions::learners = L the learner ranks 0..L-1
/// round-robin) by non-blocking sends.
///
/// Pacing: at most DistOptions::chunks_in_flight chunks unacknowledged; then the actor waits
/// for the learner's credit. New policy parameters are picked up between env steps without
/// waiting (a probe per step); the actor acts with the newest it has, and every chunk says
/// which version that was. When its share of the env steps is spent the actor ends its open
/// episode where it stands (as Agent::train does at the end of a call), says so, and waits for
/// the learner's stop, taking the messages still coming.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "hympo/agent/actor.hpp"
#include "hympo/agent/config.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/dist/message.hpp"
#include "hympo/dist/mpi.hpp"
#include "hympo/dist/options.hpp"
#include "hympo/env/env.hpp"
#include "hympo/spaces/normalizer.hpp"

namespace hympo::dist {

/// What an actor rank did.
struct ActorResult {
  std::int64_t env_steps = 0, episodes = 0, chunks = 0, aborted_episodes = 0;
  std::int64_t policy_updates = 0;  ///< parameter snapshots received
};

/// The run's layout, broadcast by the learner at the start: the agent's env steps so far (a
/// resumed run) and the env steps still to take, shared among the actors.
struct RunPlan {
  std::int64_t start_env_steps = 0, remaining = 0;
  /// Actor `index` (0-based) of `actors`: its share, the remainder to the first ones.
  std::int64_t share(int index, int actors) const {
    const std::int64_t base = remaining / actors, extra = remaining % actors;
    return base + (index < extra ? 1 : 0);
  }
};
inline RunPlan broadcast_plan(MPI_Comm comm, RunPlan p) {
  std::int64_t v[2] = {p.start_env_steps, p.remaining};
  check_mpi(MPI_Bcast(v, 2, MPI_INT64_T, 0, comm), "MPI_Bcast");
  return {v[0], v[1]};
}

/// Actor ranks L, L+1, ... send to learner ranks 0..L-1 round-robin.
inline int home_learner(int actor_rank, int learners) { return (actor_rank - learners) % learners; }

/// The communicator of the L learner ranks (MPI_Comm_split, collective over every rank of
/// `comm`); MPI_COMM_NULL on an actor rank and when there is one learner.
class LearnerGroup {
 public:
  LearnerGroup(MPI_Comm comm, int learners) {
    if (learners <= 1) return;
    const int rank = comm_rank(comm);
    check_mpi(MPI_Comm_split(comm, rank < learners ? 0 : MPI_UNDEFINED, rank, &c_), "MPI_Comm_split");
  }
  LearnerGroup(const LearnerGroup&) = delete;
  LearnerGroup& operator=(const LearnerGroup&) = delete;
  ~LearnerGroup() {
    if (c_ != MPI_COMM_NULL) MPI_Comm_free(&c_);
  }
  MPI_Comm get() const { return c_; }

 private:
  MPI_Comm c_ = MPI_COMM_NULL;
};

namespace detail {
/// The acting step's replay writes, into the chunk being filled.
template <class Space>
struct ChunkSink {
  Chunk<Space, Scalar>& chunk;
  const ObservationNormalizer* norm = nullptr;  ///< the learner's statistics, when normalising
  bool ended = false;                           ///< end_episode() was called since the last chunk went out
  bool open = false;                            ///< an episode is open: its end, at least, is still to be sent
  template <class Obs>
  void begin_episode(const Obs& o, const ChoiceMask& mask) {
    chunk.begin(o, mask);
    ended = false;
    open = true;
  }
  template <class Act, class Obs>
  void add(const Act& a, double reward, double discount, double logp, const Obs& o, const ChoiceMask& mask) {
    chunk.add(a, reward, discount, logp, o, mask);
  }
  void end_episode() { ended = true; }
  template <class M>
  void normalize(M& obs) const {
    if (norm) norm->apply(obs);
  }
};
}  // namespace detail

/// Runs actor rank `comm_rank(comm)` (>= DistOptions::learners) on `env` until the learner stops it. `seed` is the
/// run's; the actor's streams derive from it, its rank and the run's start (a resumed run draws
/// new ones).
template <class Env>
ActorResult act(MPI_Comm comm, Env& env, const AgentConfig& cfg, std::uint64_t seed, const DistOptions& d) {
  using Space = typename Env::action_space;
  d.validate();
  const int rank = comm_rank(comm), size = comm_size(comm);
  const int L = d.learners;
  if (rank < L) throw ConfigError("hympo::dist::act: ranks 0.." + std::to_string(L - 1) + " are the learners'");
  const RunPlan plan = broadcast_plan(comm, {});
  LearnerGroup group(comm, L);  // collective: the learners' communicator (none for an actor)
  const int home = home_learner(rank, L);
  const std::int64_t budget = plan.share(rank - L, size - L);
  const EnvSpec spec = env.spec();
  const std::uint64_t stream_seed =
      Rng(seed ^ 0x9e3779b97f4a7c15ull,
          static_cast<std::uint64_t>(rank) * 1000003u + static_cast<std::uint64_t>(plan.start_env_steps))
          .next_u64();
  Actor<Env> actor(spec, cfg.policy, stream_seed, uniform_exploration_of(cfg));
  ObservationNormalizer norm;
  bool normalizing = false;
  std::int64_t version = -1;
  ActorResult res;
  bool stopped = false;

  // Parameters, credits and the stop: whatever the learner sent (`wait`: block for the next).
  std::int64_t in_flight = 0;
  auto handle = [&](const MPI_Status& st) {
    if (st.MPI_TAG == tag_credit) {
      in_flight -= recv_count(comm, st);
    } else if (st.MPI_TAG == tag_stop) {
      recv_count(comm, st);
      stopped = true;
    } else if (st.MPI_TAG == tag_params) {
      const std::string bytes = recv_bytes(comm, st);
      PolicyParams p = decode_params(bytes, actor.policy().params().size(), spec.observation_dims,
                                     "policy parameters at rank " + std::to_string(rank));
      actor.policy().params().value = p.values;
      normalizing = p.has_normalizer;
      if (normalizing) norm.copy_from(p.normalizer);
      version = p.version;
      ++res.policy_updates;
    } else {
      throw Error("hympo::dist: actor rank " + std::to_string(rank) + " received unexpected tag " +
                  std::to_string(st.MPI_TAG));
    }
  };
  auto drain = [&] {
    MPI_Status st;
    while (!stopped && poll(comm, home, st)) handle(st);
  };
  auto wait_one = [&] {
    MPI_Status st;
    wait_for(comm, home, st);
    handle(st);
  };
  while (version < 0 && !stopped) wait_one();  // the initial parameters

  Chunk<Space, Scalar> chunk;
  Outbox out;
  detail::ChunkSink<Space> sink{chunk};
  std::int64_t steps = 0, sequence = 0;
  auto send = [&](ChunkEnd end) {
    chunk.rank = rank;
    chunk.sequence = sequence++;
    chunk.policy_version = version;
    chunk.end = end;
    std::string bytes = encode(chunk, spec.observation_dims);
    if (d.corrupt_every > 0 && sequence % d.corrupt_every == 0) bytes[bytes.size() / 2] ^= 0x5a;
    out.send(comm, home, tag_chunk, std::move(bytes));
    ++in_flight;
    ++res.chunks;
    chunk.clear();
    sink.ended = false;
    sink.open = end == ChunkEnd::open;
  };
  const bool verbose = false;
  while (!stopped && steps < budget) {
    drain();
    while (!stopped && in_flight >= d.chunks_in_flight) wait_one();
    if (stopped) break;
    sink.norm = normalizing ? &norm : nullptr;
    const auto o = actor.step(env, sink, steps, verbose);
    if (o.episode_ended) {
      chunk.episode_return = o.episode.episode_return;
      chunk.episode_length = o.episode.length;
      ++res.episodes;
      send(ChunkEnd::finished);
    } else if (sink.ended) {  // EpisodeAborted: the episode ends at its last good observation
      if (sink.open) send(ChunkEnd::abandoned);
    } else if (chunk.size() >= d.chunk_steps) {
      send(ChunkEnd::open);
    }
  }
  actor.abandon_episode(sink);
  if (sink.open) send(ChunkEnd::abandoned);
  res.env_steps = steps;
  res.aborted_episodes = actor.aborts().total;
  send_count(comm, home, tag_done, steps);
  while (!stopped) wait_one();
  out.wait_all();
  return res;
}

}  // namespace hympo::dist
