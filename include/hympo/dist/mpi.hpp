/// @file mpi.hpp
/// The little of MPI that distributed training uses, with errors as exceptions: message tags,
/// checked calls, receiving a message of any size as bytes, and non-blocking byte sends that
/// own their buffer until MPI is done with it. Needs <mpi.h> (CMake: HYMPO_WITH_MPI, target
/// MPI::MPI_CXX); nothing else in hympo does.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <thread>

#include "hympo/core/error.hpp"

namespace hympo::dist {

/// Message tags on the run's communicator.
enum Tag : int {
  tag_chunk = 101,   ///< actor -> learner: a sealed Chunk
  tag_done = 102,    ///< actor -> learner: the actor's budget is spent (payload: its env steps)
  tag_params = 103,  ///< learner -> actor: sealed PolicyParams
  tag_credit = 104,  ///< learner -> actor: chunks acknowledged (payload: int64 count)
  tag_stop = 105,    ///< learner -> actor: the run is over
};

inline void check_mpi(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char msg[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, msg, &len);
  throw Error(std::string("hympo::dist: ") + call + " failed: " + std::string(msg, static_cast<std::size_t>(len)));
}

/// Throws ConfigError unless MPI was initialised with at least MPI_THREAD_FUNNELED: the
/// learner's thread pool runs beside the main thread's MPI calls (MPI_Init_thread's `provided`).
inline void check_thread_level() {
  int level = 0;
  check_mpi(MPI_Query_thread(&level), "MPI_Query_thread");
  if (level < MPI_THREAD_FUNNELED)
    throw ConfigError("hympo::dist: MPI provides thread support level " + std::to_string(level) +
                      ", below MPI_THREAD_FUNNELED (" + std::to_string(MPI_THREAD_FUNNELED) +
                      "), which distributed training needs: call MPI_Init_thread(..., MPI_THREAD_FUNNELED, "
                      "&provided) and check provided");
}

inline int comm_rank(MPI_Comm c) {
  int r = 0;
  check_mpi(MPI_Comm_rank(c, &r), "MPI_Comm_rank");
  return r;
}
inline int comm_size(MPI_Comm c) {
  int n = 0;
  check_mpi(MPI_Comm_size(c, &n), "MPI_Comm_size");
  return n;
}

/// Receives the message that `st` (from a probe) describes, as bytes.
inline std::string recv_bytes(MPI_Comm c, const MPI_Status& st) {
  int n = 0;
  MPI_Status s = st;
  check_mpi(MPI_Get_count(&s, MPI_BYTE, &n), "MPI_Get_count");
  std::string buf(static_cast<std::size_t>(n), '\0');
  check_mpi(MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, c, MPI_STATUS_IGNORE), "MPI_Recv");
  return buf;
}

/// Probes for any message from `source` (MPI_ANY_SOURCE too); true and `st` when one is there.
inline bool poll(MPI_Comm c, int source, MPI_Status& st) {
  int flag = 0;
  check_mpi(MPI_Iprobe(source, MPI_ANY_TAG, c, &flag, &st), "MPI_Iprobe");
  return flag != 0;
}

/// Waits for a message from `source` without spinning: Open MPI's blocking MPI_Probe polls
/// (a waiting actor would take a core from the learner on a small machine), so this probes
/// and sleeps `pause_us` between probes.
inline void wait_for(MPI_Comm c, int source, MPI_Status& st, int pause_us = 100) {
  while (!poll(c, source, st)) std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
}

/// A small control message (a count), sent and forgotten: its 8 bytes go out eagerly.
inline void send_count(MPI_Comm c, int dest, int tag, std::int64_t n) {
  check_mpi(MPI_Send(&n, 1, MPI_INT64_T, dest, tag, c), "MPI_Send");
}
inline std::int64_t recv_count(MPI_Comm c, const MPI_Status& st) {
  std::int64_t n = 0;
  check_mpi(MPI_Recv(&n, 1, MPI_INT64_T, st.MPI_SOURCE, st.MPI_TAG, c, MPI_STATUS_IGNORE), "MPI_Recv");
  return n;
}

/// Non-blocking byte sends that keep each buffer alive until MPI has sent it.
class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  ~Outbox() {
    // Abandoned sends (an exception unwinding the run): MPI_Abort follows, nothing to wait for.
    for (auto& p : q_)
      if (p.req != MPI_REQUEST_NULL) MPI_Request_free(&p.req);
  }
  void send(MPI_Comm c, int dest, int tag, std::string bytes) {
    q_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    auto& p = q_.back();
    check_mpi(MPI_Isend(p.buf.data(), static_cast<int>(p.buf.size()), MPI_BYTE, dest, tag, c, &p.req), "MPI_Isend");
    reap();
  }
  /// Completed sends are dropped; the number still in flight.
  std::size_t reap() {
    while (!q_.empty()) {
      int done = 0;
      check_mpi(MPI_Test(&q_.front().req, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (!done) break;
      q_.pop_front();
    }
    return q_.size();
  }
  bool idle() { return reap() == 0; }
  void wait_all() {
    for (auto& p : q_) check_mpi(MPI_Wait(&p.req, MPI_STATUS_IGNORE), "MPI_Wait");
    q_.clear();
  }

 private:
  struct Pending {
    std::string buf;
    MPI_Request req;
  };
  std::deque<Pending> q_;
};

}  // namespace hympo::dist
