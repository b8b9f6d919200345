// WorkerPool: the model's one pool of threads (DESIGN.md §3 "Where the model
// goes next": threads, results bitwise independent of their count).
//
// for_blocks(n, task) calls task(b) once for every block b in [0, n), spread
// over the pool's threads (the calling thread works too) and returns when all
// are done. A caller keeps results independent of the thread count by giving
// every block its own output (a range of slots, a per-block partial sum) and
// combining the partial results in block order afterwards; the blocks must
// not depend on threads().
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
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

  /// task(b) for b = 0 .. blocks - 1, in any order and on any thread; returns when all ran.
  void for_blocks(size_t blocks, const std::function<void(size_t)>& task);

 private:
  /// Takes blocks of the current job until none is left.
  void drain();
  void work();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t)>* task_ = nullptr;
  size_t blocks_ = 0;
  size_t next_ = 0;            ///< next block to hand out (under mutex_)
  size_t running_ = 0;         ///< blocks handed out and not finished
  std::uint64_t job_ = 0;      ///< job counter: a change wakes the workers
  bool stop_ = false;
};

/// task(first, end) for the ranges [b * block, min(n, (b + 1) * block)) of
/// [0, n), on `pool` (null: in order on the calling thread). The ranges depend
/// on n and block only, never on the thread count.
void for_ranges(WorkerPool* pool, size_t n, size_t block, const std::function<void(size_t, size_t)>& task);

}  // namespace granflow
