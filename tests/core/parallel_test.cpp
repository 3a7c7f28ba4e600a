#include "pqrl/core/parallel.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pqrl/core/random.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ParallelFor, RunsEveryIndexExactlyOnceOnTheRightNumberOfWorkers) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(1000);
    std::vector<std::atomic<int>> seen(8);
    pqrl::parallel_for(runs.size(), threads, [&](std::size_t i, int worker) {
      runs[i].fetch_add(1);
      seen[static_cast<std::size_t>(worker)].store(1);
    });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << "threads " << threads;
    int workers = 0;
    for (const auto& s : seen) workers += s.load();
    EXPECT_LE(workers, threads);
    EXPECT_GE(workers, 1);
  }
  EXPECT_EQ(pqrl::worker_count(3, 8), 3);
  EXPECT_EQ(pqrl::worker_count(100, 2), 2);
  EXPECT_EQ(pqrl::worker_count(0, 4), 1);
}

// Task i draws from its own derived seed and writes slot i: the same result for any
// thread count (the contract every caller relies on).
TEST(ParallelFor, SlotResultsDoNotDependOnTheThreadCount) {
  auto run = [](int threads) {
    std::vector<std::uint64_t> out(257);
    pqrl::parallel_for(out.size(), threads, [&](std::size_t i, int) {
      pqrl::Rng rng(pqrl::derive_seed(42, i));
      std::uint64_t x = 0;
      for (int k = 0; k < 100; ++k) x ^= rng();
      out[i] = x;
    });
    return out;
  };
  const auto one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(7), one);
}

TEST(ParallelFor, RethrowsTheLowestFailingIndexAfterJoiningAll) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> running{0};
    EXPECT_THAT(
        [&] {
          pqrl::parallel_for(64, threads, [&](std::size_t i, int) {
            running.fetch_add(1);
            // Every task from 10 on fails; the single-threaded run meets 10 first, and
            // a parallel run may have run later ones too but reports the lowest (10 is
            // always handed out before 11, so it always runs).
            if (i >= 10) {
              running.fetch_sub(1);
              throw std::runtime_error("task " + std::to_string(i) + " failed");
            }
            running.fetch_sub(1);
          });
        },
        ThrowsMessage<std::runtime_error>(HasSubstr("task 10 failed")));
    EXPECT_EQ(running.load(), 0) << "a task was still running after parallel_for returned";
  }
}

TEST(ParallelFor, StopsHandingOutTasksAfterAFailure) {
  std::atomic<int> started{0};
  EXPECT_THROW(pqrl::parallel_for(100000, 2,
                                  [&](std::size_t i, int) {
                                    started.fetch_add(1);
                                    if (i == 0) throw std::invalid_argument("first");
                                    std::this_thread::yield();
                                  }),
               std::invalid_argument);
  EXPECT_LT(started.load(), 100000);
}

TEST(ParallelFor, RefusesFewerThanOneThread) {
  EXPECT_THAT([] { pqrl::parallel_for(3, 0, [](std::size_t, int) {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("threads 0 must be at least 1")));
}

TEST(ParallelFor, RefusesMoreThanTheThreadLimit) {
  EXPECT_THAT([] { pqrl::parallel_for(3, pqrl::max_threads + 1, [](std::size_t, int) {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("threads 257 above the limit 256")));
  std::atomic<int> runs{0};
  pqrl::parallel_for(3, pqrl::max_threads, [&runs](std::size_t, int) { ++runs; });
  EXPECT_EQ(runs.load(), 3);
}

}  // namespace
