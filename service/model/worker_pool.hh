// WorkerPool: the model's one pool of threads (DESIGN.md §3 "Where the model
// goes next": threads, results bitwise independent of their count).
//
// for_blocks(n, task) calls task(b) once for every block b in [0, n), spread
// over the pool's threads (the calling thread works too) and returns when all
// are done. A caller keeps results independent of the thread count by giving
// every block its own output (a range of slots, a per-block partial sum) and
// combining the partial results in block order afterwards; the blocks must
// not depend on threads().
//
// The hand-off is built for many short loops (the continuum's per-cell loops
// take tens of microseconds): a job gives each thread a contiguous share of
// the blocks (thread t: blocks [t B / T, (t + 1) B / T)), one atomic word per
// share (the job's generation, the share's end and its next block). A thread
// takes its own share first, then what is left of the others'; a block is
// claimed by a compare-exchange that fails once the job has changed, and the
// caller returns when all blocks are done (no lock on the way, and no wait
// for a worker that took no block). With the shares, the same thread
// usually runs the same blocks job after job, so the data a loop writes is
// in the cache of the core that reads it in the next loop: on this
// project's 2-core VM, whose cores at times share no cache, silo_seed's
// relaxation at 2 threads took 0.525 s with the blocks handed out in order
// and 0.459 s with the shares (docs/benchmarks.md, session 10).
// Between jobs a worker spins for kSpinMicroseconds, then sleeps on a
// condition variable until the next job (a silo at rest costs no core).
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace granflow {

class WorkerPool {
 public:
  /// threads >= 1 (1: every task runs on the calling thread).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }
  /// All cores of this machine (at least 1): the default thread count.
  static int hardware_threads();

  /// task(b) for b = 0 .. blocks - 1, in any order and on any thread; returns
  /// when all ran. Called from one thread at a time (the model's). An
  /// exception of a task is rethrown here once every thread is done.
  void for_blocks(size_t blocks, const std::function<void(size_t)>& task);

  /// How long an idle worker watches for the next job before it sleeps, us.
  static constexpr int kSpinMicroseconds = 100;

 private:
  /// Claims and runs blocks of the job of `generation`, from the share of
  /// thread `self` first, then from the others', until none is left.
  void drain(int self, std::uint64_t generation);
  /// Claims and runs the blocks of one share while the job is `generation`.
  void drain_share(int share, std::uint64_t generation);
  void work(int self);
  /// Waits for a generation other than `seen` (spinning, then asleep); false: stop.
  bool wait_for_job(std::uint64_t seen);

  // A share's word: generation (bits 40-63), end of the share (20-39), next block (0-19).
  static constexpr int kCountBits = 20;
  static constexpr std::uint64_t kCountMask = (std::uint64_t(1) << kCountBits) - 1;
  static constexpr int kGenerationBits = 64 - 2 * kCountBits;
  /// A generation as a share's word holds it.
  static std::uint64_t share_generation(std::uint64_t generation) {
    return generation & ((std::uint64_t(1) << kGenerationBits) - 1);
  }

  /// One share's word, alone in its cache line (the threads claim from their own).
  struct alignas(64) Share {
    std::atomic<std::uint64_t> word{0};
  };

  std::vector<std::thread> workers_;
  std::unique_ptr<Share[]> shares_;           ///< one per thread: the calling thread's is 0
  const std::function<void(size_t)>* task_ = nullptr;  ///< the current job's task (stable while a block runs)
  std::atomic<size_t> done_{0};               ///< blocks of the current job finished
  std::atomic<std::uint64_t> generation_{0};  ///< jobs published (and the stop): a change wakes the workers
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;                  ///< the current job's first exception (under mutex_)
  // Sleeping workers.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<int> sleeping_{0};
};

/// task(first, end) for the ranges [b * block, min(n, (b + 1) * block)) of
/// [0, n), on `pool` (null: in order on the calling thread). The ranges depend
/// on n and block only, never on the thread count.
void for_ranges(WorkerPool* pool, size_t n, size_t block, const std::function<void(size_t, size_t)>& task);

/// for_ranges for a loop whose every index writes only its own outputs, so
/// its bits do not depend on the ranges: with no pool, task(0, n) runs once on
/// the calling thread, inlined here (flatten: no std::function per block).
template <class Task>
[[gnu::flatten]] inline void for_ranges_inline(WorkerPool* pool, size_t n, size_t block, const Task& task) {
  if (!pool) {
    task(size_t(0), n);
    return;
  }
  for_ranges(pool, n, block, task);
}

/// task(row_first, row_end) over `rows` rows of `row_size` items each, in
/// blocks of whole rows of about `items` items (at least one row), as
/// for_ranges_inline.
template <class Task>
inline void for_row_ranges(WorkerPool* pool, int rows, size_t row_size, size_t items, const Task& task) {
  for_ranges_inline(pool, size_t(rows), std::max<size_t>(1, items / row_size),
                    [&](size_t first, size_t end) { task(int(first), int(end)); });
}

}  // namespace granflow
