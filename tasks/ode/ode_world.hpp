// SPDX-License-Identifier: Apache-2.0
// ODE 0.16 support shared by the robotics examples (Furuta, arm lift, peg-in-hole), following
// ../shared/notes/physics-engines.md section 2:
//  - dInitODE2(0) once per process, before any world (without it dWorldStep segfaults);
//  - ODE's error and debug handlers throw OdeError: ODE calls exit() / abort() after a handler
//    that returns, so throwing is the only way to survive an ODE error;
//  - every world gets its own self-threaded implementation (the process-wide default one
//    aborts when two threads step two worlds at the same time);
//  - a world that threw is never stepped again: its threading implementation is detached and
//    kept (freeing it asserts inside ODE), the world destroyed, and the owner rebuilds;
//  - ODE's messages ("LCP internal error") are counted, not printed;
//  - ODE's per-thread data (collision caches, with mt-collisions builds) is allocated on every
//    thread that creates or steps a world, the first time it does (a sweep's --jobs workers,
//    the threaded loop's actor), and freed when that thread ends; not only on the thread that
//    initialised ODE.
#pragma once

#include <ode/ode.h>

#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

static_assert(sizeof(dReal) == 8, "Debian's libode is built in double precision: do not define dSINGLE or dIDESINGLE");

namespace ode_support {

/// An error reported by ODE itself (dError / dDebug), e.g. a failed internal assertion.
class OdeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
inline std::string format(int num, const char* msg, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  return "ODE error " + std::to_string(num) + ": " + buf;
}
[[noreturn]] inline void throw_error(int num, const char* msg, va_list ap) { throw OdeError(format(num, msg, ap)); }
inline std::atomic<long>& message_count() {
  static std::atomic<long> n{0};
  return n;
}
inline void count_message(int, const char*, va_list) { message_count().fetch_add(1, std::memory_order_relaxed); }
inline std::mutex& leaked_mutex() {
  static std::mutex m;
  return m;
}
// Threading implementations of worlds that threw: ODE asserts when they are freed with jobs
// still listed, so they are kept (reachable, not leaked) for the life of the process.
inline std::vector<dThreadingImplementationID>& leaked() {
  static std::vector<dThreadingImplementationID> v;
  return v;
}
}  // namespace detail

namespace detail {
/// This thread's ODE data: allocated once per thread, freed at the thread's exit.
struct ThreadData {
  bool ready = false;
  ~ThreadData() {
    if (ready) dCleanupODEAllDataForThread();
  }
};
inline ThreadData& thread_data() {
  thread_local ThreadData d;
  return d;
}
}  // namespace detail

/// Initialises ODE once (thread-safe) and installs the throwing handlers. Call before threads.
inline void init() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!dInitODE2(0)) throw OdeError("dInitODE2 failed");
    if (!dCheckConfiguration("ODE_double_precision")) throw OdeError("libode is not built in double precision");
    dSetErrorHandler(&detail::throw_error);
    dSetDebugHandler(&detail::throw_error);
    dSetMessageHandler(&detail::count_message);
  });
}

/// ODE's data for the calling thread (after init()): allocated the first time, then a
/// thread_local check. World::create() and World::step() call it.
inline void ensure_thread_data() {
  init();
  detail::ThreadData& d = detail::thread_data();
  if (d.ready) return;
  if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw OdeError("dAllocateODEDataForThread failed on this thread");
  d.ready = true;
}

/// Whether the calling thread has its ODE data (for tests).
inline bool thread_data_ready() { return detail::thread_data().ready; }

/// ODE messages (e.g. "LCP internal error, s <= 0") seen by this process so far.
inline long messages() { return detail::message_count().load(); }

/// One ODE world with its own threading implementation. Not copyable; destroy() (or the
/// destructor) frees it, poison() abandons it after an OdeError.
class World {
 public:
  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World() { destroy(); }

  /// A new, empty world (the previous one, if any, is destroyed first).
  dWorldID create() {
    ensure_thread_data();
    destroy();
    world_ = dWorldCreate();
    impl_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(impl_), impl_);
    return world_;
  }
  dWorldID id() const { return world_; }
  explicit operator bool() const { return world_ != nullptr; }

  /// One dWorldStep (reproducible, unlike QuickStep). Throws OdeError; the world is then
  /// poisoned and must be rebuilt.
  void step(dReal dt) {
    if (!world_) throw OdeError("ode_support::World::step on a world that does not exist (rebuild it after an error)");
    ensure_thread_data();  // a world built on one thread may be stepped on another
    try {
      dWorldStep(world_, dt);
    } catch (...) {
      poison();
      throw;
    }
  }

  /// After an ODE error: keep the threading implementation, destroy the world.
  void poison() {
    if (!world_) return;
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    {
      std::lock_guard<std::mutex> lock(detail::leaked_mutex());
      detail::leaked().push_back(impl_);
    }
    impl_ = nullptr;
    dWorldDestroy(world_);
    world_ = nullptr;
  }

  void destroy() {
    if (!world_) return;
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dThreadingFreeImplementation(impl_);
    impl_ = nullptr;
    dWorldDestroy(world_);  // also destroys the world's bodies and joints
    world_ = nullptr;
  }

 private:
  dWorldID world_ = nullptr;
  dThreadingImplementationID impl_ = nullptr;
};

/// Wraps an angle to (-pi, pi].
inline double wrap(double a) {
  constexpr double pi = 3.14159265358979323846;
  a = std::fmod(a + pi, 2 * pi);
  if (a <= 0) a += 2 * pi;
  return a - pi;
}

}  // namespace ode_support
