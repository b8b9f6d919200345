#include "model/worker_pool.hh"

#include <algorithm>
#include <chrono>
#include <utility>

#include "model/verify.hh"

namespace granflow {

namespace {

/// A hint to the core that this is a spin-wait loop.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

WorkerPool::WorkerPool(int threads) : shares_(std::make_unique<Share[]>(size_t(threads))) {
  VERIFY(threads >= 1, "a worker pool needs at least one thread");
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

int WorkerPool::hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? int(n) : 1;
}

void WorkerPool::drain_share(int share, std::uint64_t generation) {
  std::atomic<std::uint64_t>& word_of_share = shares_[size_t(share)].word;
  for (;;) {
    std::uint64_t word = word_of_share.load(std::memory_order_acquire);
    if ((word >> (2 * kCountBits)) != generation) return;  // a later job: this one's blocks are all done
    const std::uint64_t next = word & kCountMask, end = (word >> kCountBits) & kCountMask;
    if (next >= end) return;  // every block of this share is taken
    // Fails if another thread took this block or a new job replaced the word.
    if (!word_of_share.compare_exchange_weak(word, word + 1, std::memory_order_acq_rel)) continue;
    try {
      (*task_)(size_t(next));
    } catch (...) {
      // The job's first error is rethrown by for_blocks().
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    done_.fetch_add(1, std::memory_order_release);
  }
}

void WorkerPool::drain(int self, std::uint64_t generation) {
  const int n = threads();
  for (int s = 0; s < n; ++s) drain_share((self + s) % n, generation);
}

bool WorkerPool::wait_for_job(std::uint64_t seen) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point give_up = Clock::now() + std::chrono::microseconds(kSpinMicroseconds);
  for (int spin = 0; generation_.load(std::memory_order_acquire) == seen; ++spin) {
    cpu_relax();
    if (spin % 64 == 63 && Clock::now() > give_up) {
      // Asleep: counted in sleeping_ before the generation is checked again
      // under the lock, so a caller that publishes after that check sees the
      // count and wakes it.
      std::unique_lock<std::mutex> lock(mutex_);
      sleeping_.fetch_add(1);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
      sleeping_.fetch_sub(1);
      break;
    }
  }
  return !stop_.load();
}

void WorkerPool::work(int self) {
  std::uint64_t seen = 0;
  while (wait_for_job(seen)) {
    seen = generation_.load(std::memory_order_acquire);
    drain(self, share_generation(seen));
  }
}

void WorkerPool::for_blocks(size_t blocks, const std::function<void(size_t)>& task) {
  if (workers_.empty() || blocks <= 1) {
    for (size_t b = 0; b < blocks; ++b) task(b);
    return;
  }
  VERIFY(blocks <= kCountMask, "too many blocks for one job of the worker pool");
  // The last job's blocks are all done, so no thread reads task_ now; a
  // thread still trying to claim one of them fails on the new word.
  task_ = &task;
  done_.store(0, std::memory_order_relaxed);
  // The shares of the next generation (the words hold its low kGenerationBits
  // bits: they wrap, and a job that many jobs old is long done), then the
  // generation itself, which wakes the workers.
  const std::uint64_t generation = generation_.load(std::memory_order_relaxed) + 1;
  const size_t n = size_t(threads());
  for (size_t t = 0; t < n; ++t) {
    const std::uint64_t first = t * blocks / n, end = (t + 1) * blocks / n;
    shares_[t].word.store((share_generation(generation) << (2 * kCountBits)) | (end << kCountBits) | first,
                          std::memory_order_release);
  }
  generation_.store(generation);  // sequentially consistent: before sleeping_ is read
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
  drain(0, share_generation(generation));
  for (int spin = 0; done_.load(std::memory_order_acquire) < blocks; ++spin)
    if (spin < 4096) cpu_relax();
    else std::this_thread::yield();
  task_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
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
