// TaskPool: every index runs exactly once whatever the thread count, run()
// returns only when all have, the pool is reused run after run, and the
// lowest index's exception is rethrown after every index ran.
#include "common/task_pool.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace {

TEST(TaskPool, EveryIndexRunsOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    laflector::TaskPool pool(threads);
    EXPECT_EQ(pool.threads(), std::max(1, threads));
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> hits(n);
      for (int round = 0; round < 20; ++round) pool.run(n, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 20) << threads << " threads, n " << n << ", index " << i;
    }
  }
}

TEST(TaskPool, SeveralThreadsWorkAtOnce) {
  laflector::TaskPool pool(2);
  // Index 0 waits for index 1 to start: only two threads at once get past it.
  std::atomic<bool> second{false};
  std::atomic<bool> timed_out{false};
  pool.run(2, [&](std::size_t i) {
    if (i == 1) {
      second = true;
      return;
    }
    for (int k = 0; k < 20000 && !second; ++k) std::this_thread::sleep_for(std::chrono::microseconds(100));
    timed_out = !second;
  });
  // (If the caller took both indices, index 1 ran after 0 gave up: say so.)
  EXPECT_TRUE(second.load());
  EXPECT_FALSE(timed_out.load()) << "index 1 did not start while index 0 ran: one thread only";
}

TEST(TaskPool, LowestIndexErrorIsRethrownAfterEveryIndexRan) {
  laflector::TaskPool pool(3);
  std::atomic<int> ran{0};
  try {
    pool.run(50, [&](std::size_t i) {
      ++ran;
      if (i == 7 || i == 30) throw std::runtime_error("index " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 7");
  }
  EXPECT_EQ(ran.load(), 50);
  // Still usable afterwards.
  std::atomic<int> again{0};
  pool.run(10, [&](std::size_t) { ++again; });
  EXPECT_EQ(again.load(), 10);
}

}  // namespace
