/// @file options.hpp
/// `TrainOptions`: how a run is driven (periodic evaluation, progress line, CSV curve,
/// threads, periodic checkpoints). Not part of what is learned: a resumed run may change any
/// of them, and checkpoints do not store them.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"

namespace hympo {

struct TrainOptions {
  std::int64_t eval_every = 0;  ///< evaluate at every multiple of this many env steps (0: never)
  int eval_episodes = 10;       ///< episodes per periodic evaluation
  bool threaded = false;        ///< actor thread + learner thread (else one deterministic thread)
  /// Threaded mode: the actor waits while it is more than this many env steps ahead of the
  /// learner (at updates_per_step learner steps per env step after warm-up).
  std::int64_t actor_lead = 64;
  /// Threads of each learner step, the calling one included (Learner::set_threads). 0: picked
  /// from the step's size (one thread for small networks and batches, up to the hardware's
  /// count for large ones; in threaded mode one core fewer, for the actor). Results are
  /// bit-identical at any count, so a run may be resumed with another.
  int learner_threads = 0;
  double progress_seconds = 2.0;  ///< seconds between progress lines on stderr (0: silent)
  /// The learning curve (one row per evaluation and at the end of train()); empty: none. A
  /// new agent starts the file; an agent that has trained before (a second train() call, a
  /// resumed run) appends to it.
  std::string csv_path{};
  /// Write a checkpoint to checkpoint_path at the first episode end at or after every multiple
  /// of checkpoint_every env steps (0: never), in both modes. Atomic: an interrupted save
  /// leaves the previous checkpoint intact.
  std::int64_t checkpoint_every = 0;
  std::string checkpoint_path{};

  /// Throws ConfigError naming the first invalid field.
  void validate() const;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void TrainOptions::validate() const {
  const std::string p = "TrainOptions";
  auto fail = [&](const std::string& f, double v, const char* range) { detail::throw_invalid(p, f, v, range); };
  if (eval_every < 0) fail("eval_every", static_cast<double>(eval_every), ">= 0 (0: no periodic evaluation)");
  if (actor_lead < 1) fail("actor_lead", static_cast<double>(actor_lead), ">= 1");
  if (eval_episodes < 1) fail("eval_episodes", eval_episodes, ">= 1");
  if (learner_threads < 0 || learner_threads > 256)
    fail("learner_threads", learner_threads, "0 (automatic) or [1, 256]");
  if (!(progress_seconds >= 0 && std::isfinite(progress_seconds)))
    fail("progress_seconds", progress_seconds, ">= 0 (0: silent)");
  if (checkpoint_every < 0) fail("checkpoint_every", static_cast<double>(checkpoint_every), ">= 0 (0: no checkpoints)");
  if (checkpoint_every > 0 && checkpoint_path.empty())
    throw ConfigError(p + ".checkpoint_path is empty while checkpoint_every = " + std::to_string(checkpoint_every));
}

#endif  // HYMPO_HEADER_DEFINITIONS

/// Calls v(name, field) for the options a configuration file may set (the paths and the
/// checkpoint cadence come from a program's flags).
template <class O, class V>
requires std::is_same_v<std::remove_const_t<O>, TrainOptions>
void visit_fields(O& o, V&& v) {
  v(std::string("eval_every"), o.eval_every);
  v(std::string("eval_episodes"), o.eval_episodes);
  v(std::string("threaded"), o.threaded);
  v(std::string("actor_lead"), o.actor_lead);
  v(std::string("learner_threads"), o.learner_threads);
  v(std::string("progress_seconds"), o.progress_seconds);
}

}  // namespace hympo
