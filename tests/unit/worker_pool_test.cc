// The worker pool's hand-off (model/worker_pool.hh): every block of every job
// runs exactly once, on any thread count, for short jobs in quick succession
// (the spinning hand-off) and after the workers have gone to sleep; a task's
// exception reaches the caller and the pool keeps working.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "model/worker_pool.hh"

namespace granflow {
namespace {

TEST(WorkerPool, EveryBlockOfEveryJobRunsOnce) {
  for (int threads : {2, 3, 4}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> runs(97);
    long wrong = 0;
    for (int job = 0; job < 5000; ++job) {
      const size_t blocks = 2 + size_t(job % 96);
      for (std::atomic<int>& r : runs) r.store(0);
      pool.for_blocks(blocks, [&](size_t b) { runs[b].fetch_add(1); });
      for (size_t b = 0; b < runs.size(); ++b) wrong += runs[b].load() != (b < blocks ? 1 : 0);
    }
    EXPECT_EQ(wrong, 0) << threads << " threads";
  }
}

TEST(WorkerPool, AJobAfterTheWorkersFellAsleepRuns) {
  WorkerPool pool(3);
  for (int round = 0; round < 5; ++round) {
    std::this_thread::sleep_for(std::chrono::microseconds(20 * WorkerPool::kSpinMicroseconds));
    std::atomic<int> sum{0};
    pool.for_blocks(64, [&](size_t b) { sum.fetch_add(int(b)); });
    EXPECT_EQ(sum.load(), 64 * 63 / 2);
  }
}

TEST(WorkerPool, ATasksExceptionReachesTheCallerAndThePoolGoesOn) {
  WorkerPool pool(2);
  for (int round = 0; round < 50; ++round) {
    const size_t failing = size_t(round % 8);
    EXPECT_THROW(pool.for_blocks(8, [&](size_t b) {
      if (b == failing) throw std::runtime_error("block failed");
    }), std::runtime_error);
    std::atomic<int> ran{0};
    pool.for_blocks(16, [&](size_t) { ran.fetch_add(1); });
    EXPECT_EQ(ran.load(), 16);
  }
}

}  // namespace
}  // namespace granflow
