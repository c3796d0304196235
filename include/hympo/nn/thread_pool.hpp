/// @file thread_pool.hpp
/// `ThreadPool`: the learner's small persistent pool. `run(n, f)` calls f(task, worker) for
/// every task in [0, n) on the calling thread (worker 0) and the pool's threads (1 .. size-1),
/// and returns when all are done. Tasks are handed out in order by an atomic counter, so which
/// worker runs a task varies from run to run; the results must not depend on it. The networks
/// and the learner keep that rule by splitting work into tasks whose boundaries depend only on
/// the shapes (never on the thread count), writing each task's result to its own place, and
/// summing per-task partial sums in task order afterwards: a step is bit-identical at 1, 2 or
/// any number of threads. A worker index only selects scratch memory (GEMM packing buffers).
///
/// `run` allocates nothing (the task is passed as a pointer, not a std::function). An exception
/// thrown by a task skips the tasks not yet started and is rethrown by `run` on the caller's
/// thread. Calling `run` from inside a task is an error (it would deadlock): it throws.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/types.hpp"

namespace hympo::nn {

class ThreadPool {
 public:
  /// The pool's largest size: more threads than this are refused.
  static constexpr int max_threads = 256;
  /// How long an idle thread spins before it sleeps: a step's parallel regions follow each
  /// other within microseconds, and waking a sleeping thread costs more than that (a futex
  /// wake on this project's VM: tens of microseconds). 200 us also covers the sequential parts
  /// of a small step and the acting between two steps: the pendulum's 2-thread loop ran 5-12%
  /// faster than with 50 us (docs/benchmarks.md, threads).
  static constexpr std::chrono::microseconds spin_time{200};

  /// `threads` in total, the calling thread included (1: no thread is started).
  explicit ThreadPool(int threads = 1);
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool();

  int size() const { return size_; }

  /// f(Index task, int worker) for every task in [0, tasks); returns when all have finished.
  template <class F>
  void run(Index tasks, F&& f) {
    if (tasks <= 0) return;
    if (in_task_) throw Error("ThreadPool::run: called from inside a task (nested parallel regions are not supported)");
    using Fn = std::remove_reference_t<F>;
    if (size_ == 1 || tasks == 1) {  // the same tasks in the same order, on this thread
      in_task_ = true;
      try {
        for (Index t = 0; t < tasks; ++t) f(t, 0);
      } catch (...) {
        in_task_ = false;
        throw;
      }
      in_task_ = false;
      return;
    }
    // Publish the job (every worker is idle: the previous run() waited for all of them), then
    // wake the sleeping ones. seq_cst on generation_ and sleepers_ on both sides: either this
    // thread sees a worker's sleepers_ increment and notifies it, or that worker sees the new
    // generation before it sleeps.
    call_ = [](void* ctx, Index t, int w) { (*static_cast<Fn*>(ctx))(t, w); };
    ctx_ = const_cast<void*>(static_cast<const void*>(&f));
    tasks_ = tasks;
    next_.store(0, std::memory_order_relaxed);
    busy_.store(size_ - 1);
    generation_.fetch_add(1);
    if (sleepers_.load() > 0) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      wake_.notify_all();
    }
    in_task_ = true;
    work(0);
    in_task_ = false;
    // Wait for the workers: spin first, then sleep until the last one notifies.
    if (!spin_until([this] { return busy_.load() == 0; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      caller_sleeping_.store(true);
      done_.wait(lock, [this] { return busy_.load() == 0; });
      caller_sleeping_.store(false);
    }
    std::exception_ptr error;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error = error_;
      error_ = nullptr;
    }
    if (error) std::rethrow_exception(error);
  }

 private:
  template <class Pred>
  static bool spin_until(Pred&& ready) {
    const auto until = std::chrono::steady_clock::now() + spin_time;
    for (int i = 1;; ++i) {
      if (ready()) return true;
      if (i % 64 == 0) {
        if (std::chrono::steady_clock::now() > until) return false;
        // Give the core away if another thread waits for it (more threads than cores: the
        // thread this one waits for may be that one); returns at once on an idle core.
        std::this_thread::yield();
      }
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
  }
  void work(int w) {
    for (;;) {
      const Index t = next_.fetch_add(1, std::memory_order_relaxed);
      if (t >= tasks_) return;
      try {
        call_(ctx_, t, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_.store(tasks_, std::memory_order_relaxed);  // skip the rest
      }
    }
  }
  void loop(int w);

  int size_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false}, caller_sleeping_{false};
  std::atomic<int> busy_{0}, sleepers_{0};
  void (*call_)(void*, Index, int) = nullptr;
  void* ctx_ = nullptr;
  Index tasks_ = 0;
  std::atomic<Index> next_{0};
  std::exception_ptr error_;
  static inline thread_local bool in_task_ = false;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF ThreadPool::ThreadPool(int threads) {
  if (threads < 1 || threads > max_threads)
    throw ConfigError("ThreadPool: threads = " + std::to_string(threads) + " is invalid; allowed: [1, " +
                      std::to_string(max_threads) + "]");
  size_ = threads;
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { loop(w); });
}

HYMPO_DEF ThreadPool::~ThreadPool() {
  stop_.store(true);
  generation_.fetch_add(1);
  { std::lock_guard<std::mutex> lock(mutex_); }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

HYMPO_DEF void ThreadPool::loop(int w) {
  std::uint64_t seen = 0;
  for (;;) {
    if (!spin_until([&] { return generation_.load() != seen; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      sleepers_.fetch_add(1);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
      sleepers_.fetch_sub(1);
    }
    seen = generation_.load();
    if (stop_.load()) return;
    in_task_ = true;
    work(w);
    in_task_ = false;
    if (busy_.fetch_sub(1) == 1 && caller_sleeping_.load()) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      done_.notify_one();
    }
  }
}

#endif  // HYMPO_HEADER_DEFINITIONS

/// f(task, worker) for every task in [0, tasks): on `pool` when there is one, else in order on
/// this thread (worker 0). The task split is the caller's, so both give the same results.
template <class F>
void parallel_for(ThreadPool* pool, Index tasks, F&& f) {
  if (pool) {
    pool->run(tasks, f);
  } else {
    for (Index t = 0; t < tasks; ++t) f(t, 0);
  }
}

/// Splits n items into tasks of `block` items (the last one shorter): begin of task t.
struct Blocks {
  Index n = 0, block = 1;
  Index count() const { return n == 0 ? 0 : (n + block - 1) / block; }
  Index begin(Index t) const { return t * block; }
  Index size(Index t) const { return std::min(block, n - t * block); }
};

/// Row blocks for per-row work (a weight gradient's rows): at most about 8 blocks, each a
/// multiple of 8 rows and at least 32, from the row count alone.
inline Blocks row_blocks(Index rows) {
  const Index tasks = std::max(Index(1), std::min(Index(8), rows / 32));
  Index b = (rows + tasks - 1) / tasks;
  b = ((b + 7) / 8) * 8;
  return {rows, std::max(Index(1), b)};
}

}  // namespace hympo::nn
