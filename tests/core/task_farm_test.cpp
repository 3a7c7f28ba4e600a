// The task farm in a group of one process (how every test binary runs): each task is
// computed once on the farm's threads and delivered on the calling thread; failures
// stop the hand-out and the lowest failing index is thrown. The farm over MPI ranks is
// tested in tests/mpi/ (label mpi) against the single-process run.
#include "pqrl/core/task_farm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Tasks of very different costs, as separation cells are.
pqrl::ComputeFactory sleepy_tasks() {
  return [](const std::string& context) -> pqrl::TaskCompute {
    return [context](std::size_t i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(i % 3 == 0 ? 20 : 1));
      return context + ":" + std::to_string(i * i);
    };
  };
}

TEST(TaskFarm, AGroupOfOneRunsEveryTaskOnceOnItsThreadsAndDeliversOnTheCaller) {
  if (pqrl::launched_by_mpi()) GTEST_SKIP() << "run under an MPI launcher";
  const pqrl::ProcessGroup group;
  EXPECT_EQ(group.rank(), 0);
  EXPECT_EQ(group.size(), 1);
  pqrl::TaskFarm farm(group, 3);
  const std::vector<std::size_t> tasks = {9, 2, 5, 0, 7, 3, 11, 4, 6};
  for (int run = 0; run < 2; ++run) {  // a farm serves several runs
    std::map<std::size_t, std::string> delivered;
    const auto caller = std::this_thread::get_id();
    const auto stats = farm.run("run" + std::to_string(run), tasks, sleepy_tasks(),
                                [&](std::size_t i, const std::string& result, int rank, double s) {
                                  EXPECT_EQ(std::this_thread::get_id(), caller);
                                  EXPECT_EQ(rank, 0);
                                  EXPECT_GE(s, 0.0);
                                  EXPECT_TRUE(delivered.emplace(i, result).second) << i;
                                });
    ASSERT_EQ(delivered.size(), tasks.size());
    for (std::size_t i : tasks)
      EXPECT_EQ(delivered.at(i), "run" + std::to_string(run) + ":" + std::to_string(i * i));
    ASSERT_EQ(stats.ranks.size(), 1u);
    EXPECT_EQ(stats.ranks[0].tasks, tasks.size());
    EXPECT_EQ(stats.ranks[0].slots, 3);
    // Four tasks of 20 ms: the busy time is at least theirs, and the three threads
    // overlapped them (the wall time is below the busy time).
    EXPECT_GE(stats.ranks[0].busy_seconds, 0.08);
    EXPECT_LT(stats.wall_seconds, stats.ranks[0].busy_seconds);
    const double fraction = pqrl::busy_fraction(stats.ranks[0], stats.wall_seconds);
    EXPECT_GT(fraction, 0.0);
    EXPECT_LE(fraction, 1.0 + 1e-9);
  }
  // No tasks: nothing delivered, no failure.
  int calls = 0;
  farm.run("", {}, sleepy_tasks(), [&](std::size_t, const std::string&, int, double) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(TaskFarm, TheLowestFailingTaskIsThrownAfterTheTasksUnderWayFinish) {
  if (pqrl::launched_by_mpi()) GTEST_SKIP() << "run under an MPI launcher";
  const pqrl::ProcessGroup group;
  pqrl::TaskFarm farm(group, 2);
  std::vector<std::size_t> tasks;
  for (std::size_t i = 0; i < 200; ++i) tasks.push_back(i);
  const pqrl::ComputeFactory failing = [](const std::string&) -> pqrl::TaskCompute {
    return [](std::size_t i) -> std::string {
      if (i == 3 || i == 5) throw std::domain_error("task " + std::to_string(i) + " failed");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      return "ok";
    };
  };
  std::vector<std::size_t> delivered;
  EXPECT_THAT(
      [&] {
        farm.run("", tasks, failing,
                 [&](std::size_t i, const std::string&, int, double) { delivered.push_back(i); });
      },
      ThrowsMessage<std::domain_error>(HasSubstr("task 3 failed")));
  // Tasks 0-2 were handed out before 3 and finished (the tasks under way are delivered);
  // once 3 failed no new task started: far from all 198 others came (running on, the
  // run would take 1 s; it stops after a few tens of milliseconds).
  for (std::size_t i : {0u, 1u, 2u})
    EXPECT_NE(std::find(delivered.begin(), delivered.end(), i), delivered.end()) << i;
  EXPECT_LT(delivered.size(), 50u);
  for (std::size_t i : delivered) EXPECT_TRUE(i != 3 && i != 5);

  // A failing deliver (e.g. a full disk) fails the run the same way.
  EXPECT_THAT(
      [&] {
        farm.run("", {0, 1, 2}, sleepy_tasks(), [](std::size_t i, const std::string&, int, double) {
          if (i == 1) throw std::runtime_error("cannot write cell 1");
        });
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("cannot write cell 1")));
}

TEST(TaskFarm, JobsAreBoundedAndRanksKeepTheirRoles) {
  if (pqrl::launched_by_mpi()) GTEST_SKIP() << "run under an MPI launcher";
  const pqrl::ProcessGroup group;
  EXPECT_THAT([&] { pqrl::TaskFarm farm(group, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("jobs 0 outside [1, 256]")));
  EXPECT_THAT([&] { pqrl::TaskFarm farm(group, 257); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("jobs 257 outside [1, 256]")));
  EXPECT_THAT([&] { pqrl::serve_tasks(group, 1, sleepy_tasks()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rank 0 schedules")));
  EXPECT_DOUBLE_EQ(pqrl::busy_fraction({0, 2, 3, 3.0}, 2.0), 0.75);
  EXPECT_DOUBLE_EQ(pqrl::busy_fraction({0, 2, 3, 3.0}, 0.0), 0.0);
}

}  // namespace
