// SPDX-License-Identifier: Apache-2.0
// The learner's thread pool: every task runs exactly once at any size, on several threads when
// there are several; an exception in a task reaches the caller and the pool stays usable; a
// nested region is refused; parallel_for without a pool runs the same tasks in order.
#include <catch2/catch.hpp>

#include <hympo/nn/thread_pool.hpp>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace hympo;

TEST_CASE("ThreadPool::run runs every task exactly once, at sizes 1 to 4", "[thread_pool]") {
  for (int threads = 1; threads <= 4; ++threads) {
    nn::ThreadPool pool(threads);
    CHECK(pool.size() == threads);
    for (Index tasks : {Index(0), Index(1), Index(3), Index(1000)}) {
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(tasks));
      std::atomic<int> bad_worker{0};
      pool.run(tasks, [&](Index t, int w) {
        runs[static_cast<std::size_t>(t)].fetch_add(1);
        if (w < 0 || w >= threads) bad_worker.fetch_add(1);
      });
      int wrong = 0;
      for (auto& r : runs) wrong += r.load() != 1;
      CHECK(wrong == 0);
      CHECK(bad_worker.load() == 0);
    }
  }
}

TEST_CASE("ThreadPool: tasks run on more than one thread when the pool has several", "[thread_pool]") {
  nn::ThreadPool pool(2);
  std::atomic<int> workers_seen{0};
  std::atomic<bool> w0{false}, w1{false};
  // Each task waits a little, so one thread cannot take all of them before the other wakes.
  pool.run(64, [&](Index, int w) {
    (w == 0 ? w0 : w1).store(true);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  });
  workers_seen = int(w0.load()) + int(w1.load());
  CHECK(workers_seen.load() == 2);
}

TEST_CASE("ThreadPool: a task's exception reaches the caller, and the pool keeps working", "[thread_pool]") {
  for (int threads : {1, 3}) {
    nn::ThreadPool pool(threads);
    std::atomic<int> ran{0};
    CHECK_THROWS_WITH(pool.run(100,
                               [&](Index t, int) {
                                 ran.fetch_add(1);
                                 if (t == 10) throw std::runtime_error("task 10 failed");
                               }),
                      "task 10 failed");
    CHECK(ran.load() <= 100);
    std::atomic<int> after{0};
    pool.run(50, [&](Index, int) { after.fetch_add(1); });
    CHECK(after.load() == 50);
  }
}

TEST_CASE("ThreadPool: a region inside a task is refused, not deadlocked", "[thread_pool]") {
  nn::ThreadPool pool(2);
  CHECK_THROWS_AS(pool.run(4, [&](Index, int) { pool.run(2, [](Index, int) {}); }), Error);
  std::atomic<int> after{0};
  pool.run(8, [&](Index, int) { after.fetch_add(1); });
  CHECK(after.load() == 8);
}

TEST_CASE("ThreadPool: invalid sizes are refused with the allowed range", "[thread_pool]") {
  CHECK_THROWS_WITH(nn::ThreadPool(0), Catch::Contains("threads = 0") && Catch::Contains("[1, 256]"));
  CHECK_THROWS_AS(nn::ThreadPool(257), ConfigError);
}

TEST_CASE("parallel_for without a pool runs the tasks in order on worker 0", "[thread_pool]") {
  std::vector<Index> order;
  std::set<int> workers;
  nn::parallel_for(nullptr, 5, [&](Index t, int w) {
    order.push_back(t);
    workers.insert(w);
  });
  CHECK(order == std::vector<Index>{0, 1, 2, 3, 4});
  CHECK(workers == std::set<int>{0});
}

TEST_CASE("Task blocks depend on the shape only and cover every item once", "[thread_pool]") {
  for (Index rows : {Index(1), Index(7), Index(32), Index(64), Index(200), Index(256), Index(500), Index(4096)}) {
    const nn::Blocks b = nn::row_blocks(rows);
    Index covered = 0;
    for (Index t = 0; t < b.count(); ++t) {
      CHECK(b.begin(t) == covered);
      CHECK(b.size(t) >= 1);
      covered += b.size(t);
    }
    CHECK(covered == rows);
    CHECK(b.count() <= 8);
    if (rows >= 64) CHECK(b.count() >= 2);  // large enough to split
  }
}
