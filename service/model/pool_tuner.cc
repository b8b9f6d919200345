#include "model/pool_tuner.hh"

namespace granflow {

namespace {
constexpr int kRun = PoolTuner::kTrialSteps;  // steps of one kind in a row
constexpr int kTrial = 2 * kRun;              // a trial: a run on the pool, then one on the thread
}  // namespace

bool PoolTuner::pooled() const { return step_ < kTrial ? step_ < kRun : keep_pool_; }

void PoolTuner::record(double seconds) {
  // The first steps of a run move the data to the other cache: not counted.
  if (step_ < kTrial && step_ % kRun >= kSettleSteps) trial_seconds_[step_ < kRun ? 1 : 0] += seconds;
  ++step_;
  if (step_ == kTrial) keep_pool_ = trial_seconds_[1] < trial_seconds_[0];
  if (step_ == kTrial + kKeepSteps) {
    step_ = 0;
    trial_seconds_[0] = trial_seconds_[1] = 0.0;
  }
}

}  // namespace granflow
