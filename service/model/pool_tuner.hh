// PoolTuner: whether a run of short loops goes faster on the worker pool or
// on the calling thread, found by timing both (issue 11: the continuum's
// loops over a coarse grid).
//
// On a machine whose cores share a cache, silo_seed's continuum (1,680 cells)
// ran its 20 tau in 0.25 s on 2 threads against 0.33 s on one; on the same
// 2-core VM at another time, with its two cores farther apart (a cache line's
// round trip 330 ns), in 0.41 s. Which holds is known only by measuring, and
// can change while a run goes on. So the tuner runs kTrialSteps steps on the
// pool, then kTrialSteps on the calling thread, compares their wall times
// (without the first kSettleSteps of each run: they pay for moving the data
// to the other core's cache, and steps alternating one by one made the
// thread look as slow as the pool), keeps the faster for the next kKeepSteps
// steps, and tries again. The choice changes only where the work runs: every
// loop it gates computes the same bits either way (WorkerPool's blocks are
// fixed by the data), so a run's results never depend on it.
#pragma once

namespace granflow {

class PoolTuner {
 public:
  /// Steps of each kind per trial (the pool's run first), the first steps of
  /// each run left uncounted, and the steps kept after a trial.
  static constexpr int kTrialSteps = 8;
  static constexpr int kSettleSteps = 2;
  static constexpr int kKeepSteps = 500;

  /// Whether the next step runs its loops on the pool.
  bool pooled() const;
  /// The step just taken (as pooled() said) took `seconds` of wall time.
  void record(double seconds);

 private:
  int step_ = 0;               ///< steps since the current trial began
  double trial_seconds_[2]{};  ///< the trial's wall time, on the thread [0] and on the pool [1]
  bool keep_pool_ = false;     ///< the last trial's winner
};

}  // namespace granflow
