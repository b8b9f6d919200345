// PoolTuner (pool_tuner.hh): times a run of steps on the pool and one on the
// calling thread, keeps the faster for kKeepSteps steps, then tries again, so
// a change of the machine's state during a run is followed.
#include <gtest/gtest.h>

#include "model/pool_tuner.hh"

namespace granflow {
namespace {

/// Runs `steps` steps, each taking `pool_seconds` on the pool and `thread_seconds`
/// on the calling thread; returns how many ran on the pool.
int run(PoolTuner& tuner, int steps, double pool_seconds, double thread_seconds) {
  int on_pool = 0;
  for (int n = 0; n < steps; ++n) {
    const bool pooled = tuner.pooled();
    on_pool += pooled;
    tuner.record(pooled ? pool_seconds : thread_seconds);
  }
  return on_pool;
}

constexpr int kTrial = 2 * PoolTuner::kTrialSteps;
constexpr int kCycle = kTrial + PoolTuner::kKeepSteps;

TEST(PoolTuner, ATrialRunsOnThePoolThenOnTheThread) {
  PoolTuner tuner;
  for (int n = 0; n < kTrial; ++n) {
    EXPECT_EQ(tuner.pooled(), n < PoolTuner::kTrialSteps) << "step " << n;
    tuner.record(1e-4);
  }
}

TEST(PoolTuner, TheFirstStepsOfARunDoNotCount) {
  // The pool's settling steps are slow (the data moves), its settled ones fast:
  // the pool is kept.
  PoolTuner tuner;
  for (int n = 0; n < kTrial; ++n) {
    const bool settling = n % PoolTuner::kTrialSteps < PoolTuner::kSettleSteps;
    tuner.record(tuner.pooled() ? (settling ? 1e-2 : 1e-4) : 2e-4);
  }
  EXPECT_TRUE(tuner.pooled());
}

TEST(PoolTuner, KeepsThePoolWhereItIsFaster) {
  PoolTuner tuner;
  EXPECT_EQ(run(tuner, kCycle, 1e-4, 2e-4), PoolTuner::kTrialSteps + PoolTuner::kKeepSteps);
}

TEST(PoolTuner, KeepsTheCallingThreadWhereThePoolIsSlower) {
  PoolTuner tuner;
  EXPECT_EQ(run(tuner, kCycle, 3e-4, 2e-4), PoolTuner::kTrialSteps);
}

TEST(PoolTuner, FollowsAChangeAtTheNextTrial) {
  PoolTuner tuner;
  run(tuner, kCycle, 3e-4, 2e-4);  // the pool slower: the thread kept
  // Now the pool is faster: the next trial finds it and the steps after run on it.
  EXPECT_EQ(run(tuner, kCycle, 1e-4, 2e-4), PoolTuner::kTrialSteps + PoolTuner::kKeepSteps);
  EXPECT_TRUE(tuner.pooled());
}

}  // namespace
}  // namespace granflow
