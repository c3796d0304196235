/// @file callbacks.hpp
/// Callbacks are trailing arguments of Agent::train(): objects with any of the optional hooks
///   on_episode(const EpisodeInfo&)   after each finished episode
///   on_update(const UpdateStats&)    after each learner step
///   on_eval(const EvalInfo&)         after each periodic evaluation
///   on_status(const RunStatus&)      after each env step (single thread) or loop turn (threaded)
///   on_end(const RunStatus&)         once, when train() finishes
/// each returning void or bool (true stops training; on_end's result is ignored). A hook is
/// detected with a requires-expression, so a callback implements only what it needs. All
/// hooks run on the calling thread, in both modes.
///
/// Two ordinary callbacks ship here: `ProgressLine` (a line on stderr every few seconds) and
/// `CsvCurve` (the learning curve); TrainOptions::progress_seconds and csv_path make the
/// agent pass them, and users can pass their own instead.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>
#include <type_traits>

#include "hympo/agent/train_result.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/mpo/stats.hpp"

namespace hympo {

namespace detail {
// Calls `hook` on each callback that has the member it names (its trailing return type makes
// the lambda SFINAE-friendly); a result convertible to bool and true means "stop".
template <class Hook, class... C>
bool call_each(Hook&& hook, C&... cbs) {
  bool stop = false;
  auto one = [&](auto& c) {
    if constexpr (std::is_invocable_v<Hook&, decltype(c)>) {
      if constexpr (std::is_convertible_v<std::invoke_result_t<Hook&, decltype(c)>, bool>)
        stop = bool(hook(c)) || stop;
      else
        hook(c);
    }
  };
  (one(cbs), ...);
  return stop;
}
}  // namespace detail

/// Calls one hook on every callback that has it; true when any asked to stop.
template <class... C>
bool notify_episode(const EpisodeInfo& e, C&... cbs) {
  return detail::call_each([&](auto& c) -> decltype(c.on_episode(e)) { return c.on_episode(e); }, cbs...);
}
template <class... C>
bool notify_update(const mpo::UpdateStats& s, C&... cbs) {
  return detail::call_each([&](auto& c) -> decltype(c.on_update(s)) { return c.on_update(s); }, cbs...);
}
template <class... C>
bool notify_eval(const EvalInfo& e, C&... cbs) {
  return detail::call_each([&](auto& c) -> decltype(c.on_eval(e)) { return c.on_eval(e); }, cbs...);
}
template <class... C>
bool notify_status(const RunStatus& s, C&... cbs) {
  return detail::call_each([&](auto& c) -> decltype(c.on_status(s)) { return c.on_status(s); }, cbs...);
}
/// on_end's result is ignored.
template <class... C>
void notify_end(const RunStatus& s, C&... cbs) {
  detail::call_each([&](auto& c) -> decltype(c.on_end(s)) { return c.on_end(s); }, cbs...);
}

/// The hooks as the training loops see them: one interface, so that the loops compile once
/// per environment type whatever callbacks a train() call is given (HookSet<C...> forwards to
/// the callbacks' hooks).
class Hooks {
 public:
  virtual bool episode(const EpisodeInfo& e) = 0;
  virtual bool update(const mpo::UpdateStats& s) = 0;
  virtual bool eval(const EvalInfo& e) = 0;
  virtual bool status(const RunStatus& s) = 0;
  virtual void end(const RunStatus& s) = 0;

 protected:
  ~Hooks() = default;
};

template <class... C>
class HookSet final : public Hooks {
 public:
  explicit HookSet(C&... cbs) : cbs_(cbs...) {}
  bool episode(const EpisodeInfo& e) override {
    return std::apply([&](auto&... c) { return notify_episode(e, c...); }, cbs_);
  }
  bool update(const mpo::UpdateStats& s) override {
    return std::apply([&](auto&... c) { return notify_update(s, c...); }, cbs_);
  }
  bool eval(const EvalInfo& e) override {
    return std::apply([&](auto&... c) { return notify_eval(e, c...); }, cbs_);
  }
  bool status(const RunStatus& s) override {
    return std::apply([&](auto&... c) { return notify_status(s, c...); }, cbs_);
  }
  void end(const RunStatus& s) override {
    std::apply([&](auto&... c) { notify_end(s, c...); }, cbs_);
  }

 private:
  std::tuple<C&...> cbs_;
};

/// A callback that may be absent: forwards on_status, on_eval and on_end to `*p` when set.
template <class T>
struct OptionalCallback {
  T* p = nullptr;
  void on_status(const RunStatus& s) requires requires(T& t) { t.on_status(s); }
  {
    if (p) p->on_status(s);
  }
  void on_eval(const EvalInfo& e) requires requires(T& t) { t.on_eval(e); }
  {
    if (p) p->on_eval(e);
  }
  void on_end(const RunStatus& s) requires requires(T& t) { t.on_end(s); }
  {
    if (p) p->on_end(s);
  }
};

/// A progress line on stderr at most every `seconds` (and one at the end).
class ProgressLine {
 public:
  explicit ProgressLine(double seconds = 2.0) : every_(seconds) {}
  void on_status(const RunStatus& s) {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() >= every_) print(s, now);
  }
  void on_end(const RunStatus& s) { print(s, Clock::now()); }

 private:
  using Clock = std::chrono::steady_clock;
  void print(const RunStatus& s, Clock::time_point now);
  double every_;
  Clock::time_point last_ = Clock::now();
  std::int64_t last_updates_ = 0;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void ProgressLine::print(const RunStatus& s, Clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_).count();
  const double ups = dt > 0 ? static_cast<double>(s.call_learner_steps - last_updates_) / dt : 0.0;
  const double eta_s = s.call_env_steps > 0 ? s.wall_s * static_cast<double>(s.call_target - s.call_env_steps) /
                                                  static_cast<double>(s.call_env_steps)
                                            : 0.0;
  const auto& t = s.last_stats;
  std::fprintf(stderr,
               "[hympo] step %lld/%lld  ep %lld  return %.1f  eval %.1f  upd %lld (%.0f/s)  eta %.3g  "
               "kl/eps q %.2f mean %.2f std %.2f disc %.2f  sigma [%.3g, %.3g]  ETA %.0fs",
               static_cast<long long>(s.call_env_steps), static_cast<long long>(s.call_target),
               static_cast<long long>(s.episodes), s.train_return, s.eval_return,
               static_cast<long long>(s.learner_steps), ups, t.temperature, t.kl_q_rel, t.kl_mean_rel, t.kl_std_rel,
               t.kl_discrete_rel, t.std_min, t.std_max, eta_s);
  if (s.rate_limited > 0) std::fprintf(stderr, "  paced by replay.max_transition_use");
  if (s.policy_lag_max >= 0)
    std::fprintf(stderr, "  lag max %lld mean %.1f  dropped %lld", static_cast<long long>(s.policy_lag_max),
                 s.policy_lag_mean, static_cast<long long>(s.dropped_messages));
  std::fputc('\n', stderr);
  last_ = now;
  last_updates_ = s.call_learner_steps;
}

#endif  // HYMPO_HEADER_DEFINITIONS

/// The learning curve as CSV: a row per periodic evaluation and one at the end of train().
/// `append` continues an existing file (a resumed run) instead of starting it anew. Every
/// write is checked: a full disk is an IoError naming the file, not a silently short curve.
class CsvCurve {
 public:
  static constexpr const char* header =
      "env_steps,learner_steps,episodes,wall_s,train_return,eval_return,critic_loss,temperature,"
      "kl_q_rel,kl_mean_rel,kl_std_rel,kl_discrete_rel,std_min,std_max,q_mean";

  explicit CsvCurve(std::string path, bool append = false);
  void on_status(const RunStatus& s) { last_ = s; }
  void on_eval(const EvalInfo& e) {
    RunStatus s = last_;
    s.env_steps = e.env_steps;
    s.learner_steps = e.learner_steps;
    s.wall_s = e.wall_s;
    row(s, e.mean_return);
  }
  void on_end(const RunStatus& s) { row(s, s.eval_return); }

 private:
  void row(const RunStatus& s, double eval_return);
  void flush();
  std::string path_;
  std::ofstream f_;
  RunStatus last_{};
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF CsvCurve::CsvCurve(std::string path, bool append) : path_(std::move(path)) {
  std::ifstream probe(path_);
  const bool has_rows = append && probe && probe.peek() != std::ifstream::traits_type::eof();
  f_.open(path_, append ? std::ios::app : std::ios::trunc);
  if (!f_) throw IoError("cannot write the learning curve to " + path_);
  if (!has_rows) f_ << header << '\n';
  flush();
}

HYMPO_DEF void CsvCurve::row(const RunStatus& s, double eval_return) {
  const auto& t = s.last_stats;
  f_ << s.env_steps << ',' << s.learner_steps << ',' << s.episodes << ',' << s.wall_s << ',' << s.train_return << ','
     << eval_return << ',' << t.critic_loss << ',' << t.temperature << ',' << t.kl_q_rel << ',' << t.kl_mean_rel << ','
     << t.kl_std_rel << ',' << t.kl_discrete_rel << ',' << t.std_min << ',' << t.std_max << ',' << t.q_mean << '\n';
  flush();
}

HYMPO_DEF void CsvCurve::flush() {
  f_.flush();
  if (!f_) throw IoError("writing the learning curve " + path_ + " failed (disk full?)");
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo
