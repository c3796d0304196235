// SPDX-License-Identifier: Apache-2.0
// One acting step, one behaviour in both training loops (single thread and threaded): the
// step numbers in errors, periodic evaluations at absolute multiples of eval_every, periodic
// checkpoints, the update budget across train() calls, and every way the calling thread can
// fail in threaded mode (the exception reaches the caller, the agent stays usable).
#include <catch2/catch.hpp>

#include <hympo/agent/agent.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;

namespace {
AgentConfig cfg() { return toy::tiny_config(16, 16, 100); }
struct Evals {
  std::vector<std::int64_t> at;
  void on_eval(const EvalInfo& e) { at.push_back(e.env_steps); }
};
}  // namespace

TEST_CASE("Errors carry the agent's total step count in both modes", "[loops][env]") {
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    toy::Faulty env{50, false};
    Agent<toy::Faulty> agent(env.spec(), cfg(), 1, toy::quiet(threaded));
    agent.train(env, 30);
    // The second call starts a new episode; the environment fails at its 50th step after that
    // reset: the agent's step 30 + 50.
    CHECK_THROWS_WITH(agent.train(env, 100), Catch::Contains("faulty-env at step 80"));
  }
}

TEST_CASE("Periodic evaluations happen at absolute multiples of eval_every in both modes", "[loops][eval]") {
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    toy::PointMass env, eval_env;
    TrainOptions o = toy::quiet(threaded);
    o.eval_every = 100;
    o.eval_episodes = 1;
    Agent<toy::PointMass> agent(env.spec(), cfg(), 3, o);
    agent.train(env, eval_env, 250);
    Evals e;
    const TrainResult r = agent.train(env, eval_env, 500, e);
    REQUIRE(!e.at.empty());
    CHECK(r.evals.size() == e.at.size());
    if (!threaded) {
      CHECK(e.at == std::vector<std::int64_t>{300, 400, 500, 600, 700});
    } else {
      // The actor runs at most actor_lead (64) env steps ahead: each multiple is evaluated
      // once, at the actor's step count then, at most the lead past it.
      CHECK(e.at.front() >= 300);
      CHECK(e.at.front() < 300 + 100);
      for (std::size_t i = 1; i < e.at.size(); ++i) CHECK(e.at[i] / 100 > e.at[i - 1] / 100);
    }
  }
}

TEST_CASE("Periodic checkpoints are written in both modes, at episode ends, and load", "[loops][checkpoint]") {
  const auto dir = testfiles::temp_dir("loops_ckpt");
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    const auto file = dir / (threaded ? "t.hympo" : "s.hympo");
    std::filesystem::remove(file);
    toy::PointMass env;
    TrainOptions o = toy::quiet(threaded);
    o.checkpoint_every = 100;
    o.checkpoint_path = file.string();
    Agent<toy::PointMass> agent(env.spec(), cfg(), 4, o);
    agent.train(env, 300);
    REQUIRE(std::filesystem::exists(file));
    const Agent<toy::PointMass> b = Agent<toy::PointMass>::load(file.string());
    // Saved at the first episode end (a multiple of 40) at or after 100 and 200; the 300th
    // step is mid-episode, so the last file is the one of step 200.
    CHECK(b.total_env_steps() == 200);
    CHECK(b.total_episodes() == 5);
    CHECK(b.between_episodes());
    CHECK(b.learner().steps() >= 1);
  }
}

TEST_CASE("The update budget counts from the call's start in both modes", "[loops][budget]") {
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    toy::PointMass env;
    Agent<toy::PointMass> agent(env.spec(), cfg(), 5, toy::quiet(threaded));
    agent.train(env, 400);
    const TrainResult r = agent.train(env, 600);
    // updates_per_step = 1 after 100 warm-up steps: 1000 - 100 + 1 updates over both calls.
    CHECK(r.learner_steps == 1000 - 100 + 1);
    CHECK(r.total_env_steps == 1000);
  }
}

TEST_CASE("Threaded mode: the learner keeps up with the actor (no offline learning)", "[loops][threads]") {
  toy::PointMass env;
  struct Lag {
    std::int64_t worst = 0, learner = 0;
    void on_update(const UpdateStats&) { ++learner; }
    void on_status(const RunStatus& s) {
      if (s.env_steps > 100) worst = std::max(worst, (s.env_steps - 100 + 1) - s.learner_steps);
    }
  } lag;
  TrainOptions o = toy::quiet(true);
  o.actor_lead = 20;
  Agent<toy::PointMass> agent(env.spec(), cfg(), 6, o);
  agent.train(env, 1500, lag);
  // The actor waits while it is more than 20 steps ahead; the status is read between the
  // learner's steps, so the lag seen is at most the lead plus the steps taken since.
  CHECK(lag.worst <= 20 + 2);
  CHECK(lag.learner == 1500 - 100 + 1);
}

namespace {
/// The point mass, sleeping 300 microseconds a step: a slow actor (the check holds whichever
/// side is slower).
struct SlowPointMass : toy::PointMass {
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    std::this_thread::sleep_for(std::chrono::microseconds(300));
    return PointMass::step(a);
  }
};
/// The rows of a CsvCurve file as (env_steps, learner_steps).
std::vector<std::pair<std::int64_t, std::int64_t>> csv_steps(const std::filesystem::path& file) {
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);
  REQUIRE(line.rfind("env_steps,learner_steps,", 0) == 0);
  std::vector<std::pair<std::int64_t, std::int64_t>> rows;
  while (std::getline(f, line)) {
    const auto comma = line.find(',');
    rows.emplace_back(std::stoll(line.substr(0, comma)), std::stoll(line.substr(comma + 1)));
  }
  return rows;
}
/// Trains `env` threaded with evaluations every 100 steps and checks every CSV row after the
/// warm-up: the learner never runs ahead of updates_per_step (1) x the env steps past the
/// warm-up, and lags by at most actor_lead (+2: the steps taken while the row is written).
template <class Env>
void check_rows_advance_together(Env env, const AgentConfig& c, std::int64_t steps, const std::string& tag) {
  const auto dir = testfiles::temp_dir("loops_csv");
  const auto file = dir / (tag + ".csv");
  std::filesystem::remove(file);
  TrainOptions o = toy::quiet(true);
  o.actor_lead = 20;
  o.eval_every = 100;
  o.eval_episodes = 1;
  o.csv_path = file.string();
  Agent<Env> agent(env.spec(), c, 8, o);
  Env eval_env = env;
  agent.train(env, eval_env, steps);
  const auto rows = csv_steps(file);
  REQUIRE(rows.size() >= static_cast<std::size_t>(steps / 100));
  for (const auto& [env_steps, learner_steps] : rows) {
    INFO(tag << ": row env_steps " << env_steps << ", learner_steps " << learner_steps);
    const std::int64_t owed = std::max<std::int64_t>(0, env_steps - c.warmup_steps + 1);
    CHECK(learner_steps <= owed);
    if (env_steps > c.warmup_steps) CHECK(owed - learner_steps <= 20 + 2);
  }
}
}  // namespace

TEST_CASE("Threaded mode: the CSV rows show env and learner steps advancing together", "[loops][threads]") {
  SECTION("a slow environment (the learner waits for data)") {
    check_rows_advance_together(SlowPointMass{}, cfg(), 400, "slow_env");
  }
  SECTION("a slow learner (the actor waits for updates)") {
    check_rows_advance_together(toy::PointMass{}, toy::tiny_config(32, 32, 100), 400, "slow_learner");
  }
}

TEST_CASE("Threaded mode: an exception on the calling thread reaches the caller, the agent stays usable",
          "[loops][threads]") {
  const auto dir = testfiles::temp_dir("loops_throw");
  SECTION("the evaluation environment throws") {
    toy::FailingEval env, eval_env;
    eval_env.throw_at_reset = 1;
    TrainOptions o = toy::quiet(true);
    o.eval_every = 200;
    Agent<toy::FailingEval> agent(env.spec(), cfg(), 7, o);
    CHECK_THROWS_WITH(agent.train(env, eval_env, 1000), Catch::Contains("eval env refused the reset"));
    agent.save((dir / "a.hympo").string());
    CHECK(Agent<toy::FailingEval>::load((dir / "a.hympo").string()).total_env_steps() == agent.total_env_steps());
  }
  SECTION("a callback throws") {
    toy::PointMass env;
    struct Thrower {
      int n = 0;
      void on_update(const UpdateStats&) {
        if (++n == 50) throw std::runtime_error("callback failed");
      }
    } thrower;
    Agent<toy::PointMass> agent(env.spec(), cfg(), 8, toy::quiet(true));
    CHECK_THROWS_WITH(agent.train(env, 2000, thrower), "callback failed");
    agent.save((dir / "b.hympo").string());
    CHECK(Agent<toy::PointMass>::load((dir / "b.hympo").string()).learner().steps() == agent.learner().steps());
    CHECK(agent.train(env, 100).env_steps == 100);  // and it trains on
  }
  SECTION("a checkpoint cannot be written") {
    toy::PointMass env;
    TrainOptions o = toy::quiet(true);
    o.checkpoint_every = 100;
    o.checkpoint_path = (dir / "no_such_dir" / "c.hympo").string();
    Agent<toy::PointMass> agent(env.spec(), cfg(), 9, o);
    CHECK_THROWS_AS(agent.train(env, 1000), IoError);
  }
}

TEST_CASE("save() from a callback holds a state at rest in both modes, and every file loads", "[loops][checkpoint]") {
  // In threaded mode the actor thread writes the replay, its random states and its policy
  // while callbacks run on the calling thread; save() parks it at a step boundary first. At
  // rest every env step taken is one stored transition: a file that caught the actor between
  // the two (or mid-write) would hold more or fewer (and ThreadSanitizer reports the race).
  // The environment takes 200 us a step and the actor may run far ahead, so that it is mostly
  // stepping, not waiting, when a callback saves.
  struct Slow : toy::PointMass {
    hympo::TimeStep step(const hympo::Action<action_space>& a) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      return PointMass::step(a);
    }
  };
  const auto dir = testfiles::temp_dir("loops_save_cb");
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    Slow env;
    TrainOptions o = toy::quiet(threaded);
    o.actor_lead = 100000;
    Agent<Slow> agent(env.spec(), cfg(), 21, o);
    struct Saver {
      Agent<Slow>* agent;
      std::filesystem::path dir;
      std::vector<std::string> files;
      std::int64_t next = 300;
      void on_status(const RunStatus& r) {
        if (r.env_steps < next || files.size() >= 6) return;
        next = r.env_steps + 300;
        files.push_back((dir / ("cb" + std::to_string(files.size()) + ".hympo")).string());
        agent->save(files.back());
      }
    } saver{&agent, dir, {}};
    agent.train(env, 2500, saver);
    REQUIRE(saver.files.size() == 6);
    std::int64_t last = 0;
    for (const auto& f : saver.files) {
      const auto b = Agent<Slow>::load(f);
      INFO(f << ": env steps " << b.total_env_steps() << ", transitions " << b.replay().transitions_added());
      CHECK(b.replay().transitions_added() == b.total_env_steps());
      CHECK(b.total_env_steps() > last);
      last = b.total_env_steps();
    }
    CHECK(agent.train(env, 200).env_steps == 200);  // the actor was let go each time
  }
}

TEST_CASE("Threaded mode: after the environment throws, no learner step or callback runs", "[loops][threads]") {
  // The actor may run up to actor_lead env steps ahead of the learner; the steps the learner
  // still owes when the environment throws are not paid, and no callback sees a run that has
  // already failed: at most the loop turn under way when it threw, and one more begun while
  // the exception unwound to the actor thread's handler. Before, the learner paid the
  // hundreds of steps it owed, each with its callbacks.
  struct Throwing : toy::PointMass {
    std::shared_ptr<std::atomic<bool>> failed = std::make_shared<std::atomic<bool>>(false);
    int steps = 0;
    hympo::TimeStep step(const hympo::Action<action_space>& a) {
      if (++steps == 1500) {
        failed->store(true);
        throw EnvironmentError("the robot stopped");
      }
      return PointMass::step(a);
    }
  } env;
  TrainOptions o = toy::quiet(true);
  o.actor_lead = 1000;
  Agent<Throwing> agent(env.spec(), cfg(), 22, o);
  struct Late {
    std::shared_ptr<std::atomic<bool>> failed;
    int updates_after = 0, statuses_after = 0;
    void on_update(const UpdateStats&) { updates_after += failed->load() ? 1 : 0; }
    void on_status(const RunStatus&) { statuses_after += failed->load() ? 1 : 0; }
  } late{env.failed};
  CHECK_THROWS_WITH(agent.train(env, 5000, late), Catch::Contains("the robot stopped"));
  CHECK(late.updates_after <= 2);
  CHECK(late.statuses_after <= 2);
}

TEST_CASE("A run paced by replay.max_transition_use says so in both modes", "[loops][budget]") {
  for (bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    toy::PointMass env;
    AgentConfig c = cfg();  // batch 16 sequences: 16 x sequence_length transitions a step
    c.replay.max_transition_use = 4;
    Agent<toy::PointMass> limited(env.spec(), c, 3, toy::quiet(threaded));
    const TrainResult r = limited.train(env, 1500);
    INFO("learner steps " << r.learner_steps << ", rate_limited " << r.rate_limited);
    CHECK(r.rate_limited > 0);
    // At most 4 uses per inserted transition: 4 x 1500 / (16 x T) steps, far below the 1400
    // that updates_per_step = 1 asks after warm-up.
    const double cap = 4.0 * 1500 / static_cast<double>(16 * c.replay.sequence_length);
    CHECK(static_cast<double>(r.learner_steps) <= cap + 1);
    c.replay.max_transition_use = 0;  // no cap: updates_per_step alone
    Agent<toy::PointMass> free(env.spec(), c, 3, toy::quiet(threaded));
    const TrainResult f = free.train(env, 1500);
    CHECK(f.rate_limited == 0);
    CHECK(f.learner_steps > 4 * r.learner_steps);
  }
}

TEST_CASE("A second train() appends to the CSV curve, a new agent starts it", "[loops][csv]") {
  const auto dir = testfiles::temp_dir("loops_csv");
  const auto file = dir / "curve.csv";
  toy::PointMass env, eval_env;
  TrainOptions o = toy::quiet();
  o.csv_path = file.string();
  o.eval_every = 100;
  o.eval_episodes = 1;
  Agent<toy::PointMass> a(env.spec(), cfg(), 2, o);
  a.train(env, eval_env, 200);  // rows at 100, 200 and the end
  a.train(env, eval_env, 200);  // 300, 400, end
  const std::string text = testfiles::slurp(file);
  CHECK(std::count(text.begin(), text.end(), '\n') == 1 + 6);
  CHECK(text.rfind("env_steps,", 0) == 0);
  CHECK(text.find("env_steps,", 1) == std::string::npos);  // one header
  Agent<toy::PointMass> b(env.spec(), cfg(), 2, o);
  b.train(env, eval_env, 100);
  const std::string again = testfiles::slurp(file);
  CHECK(std::count(again.begin(), again.end(), '\n') == 1 + 2);
}
