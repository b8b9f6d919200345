#include "model/worker_pool.hh"

#include <algorithm>

#include "model/verify.hh"

namespace granflow {

WorkerPool::WorkerPool(int threads) {
  VERIFY(threads >= 1, "a worker pool needs at least one thread");
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

int WorkerPool::hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? int(n) : 1;
}

void WorkerPool::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (next_ < blocks_) {
    const size_t b = next_++;
    ++running_;
    lock.unlock();
    (*task_)(b);
    lock.lock();
    if (--running_ == 0 && next_ >= blocks_) done_.notify_all();
  }
}

void WorkerPool::work() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || job_ != seen; });
      if (stop_) return;
      seen = job_;
    }
    drain();
  }
}

void WorkerPool::for_blocks(size_t blocks, const std::function<void(size_t)>& task) {
  if (workers_.empty() || blocks <= 1) {
    for (size_t b = 0; b < blocks; ++b) task(b);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    blocks_ = blocks;
    next_ = 0;
    running_ = 0;
    ++job_;
  }
  wake_.notify_all();
  drain();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return next_ >= blocks_ && running_ == 0; });
  task_ = nullptr;
}

void for_ranges(WorkerPool* pool, size_t n, size_t block, const std::function<void(size_t, size_t)>& task) {
  VERIFY(block > 0, "ranges need a positive block size");
  const size_t blocks = (n + block - 1) / block;
  const std::function<void(size_t)> range = [&](size_t b) { task(b * block, std::min(n, (b + 1) * block)); };
  if (pool) pool->for_blocks(blocks, range);
  else
    for (size_t b = 0; b < blocks; ++b) range(b);
}

}  // namespace granflow
