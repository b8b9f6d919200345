#include "io/session_writer_thread.hh"

#include <pthread.h>

#include <csignal>
#include <stdexcept>
#include <utility>

#include "io/hdf5_errors.hh"

namespace granflow {

SessionWriterThread::SessionWriterThread(std::unique_ptr<SessionWriter> writer, std::optional<SidecarLayout> sidecar)
    : writer_(std::move(writer)),
      sidecar_(sidecar ? std::make_unique<LiveSidecar>(writer_->path(), *sidecar) : nullptr),
      thread_([this] { loop(); }) {}

SessionWriterThread::~SessionWriterThread() {
  stop_and_join();
  try {
    writer_->close();
  } catch (...) {  // the destructor's close is best effort; close() reports
  }
}

void SessionWriterThread::append(const FrameView& frame) {
  push(OwnedFrame::copy_of(frame));
  ++frames_queued_;
}

void SessionWriterThread::append_particles(double time, int64_t step, const Particles& particles) {
  push(Snapshot{time, step, particles});
  ++snapshots_queued_;
}

void SessionWriterThread::push(Item item) {
  if (closed_) throw std::logic_error("SessionWriterThread: append after close");
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return failure_ || queue_.size() < kMaxPending; });
  if (failure_) {
    lock.unlock();
    rethrow_failure();
  }
  queue_.push_back(std::move(item));
  changed_.notify_all();
}

void SessionWriterThread::loop() {
  // HDF5's error handler is per thread: without it a failed write would print
  // HDF5's own stack to stderr and name no cause (hdf5_errors.hh).
  install_hdf5_error_handler();
  // SIGINT and SIGTERM go to the threads that handle them (the run's loop).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, all written
    Item& item = queue_.front();
    lock.unlock();
    std::exception_ptr failed;
    try {
      if (const auto* f = std::get_if<OwnedFrame>(&item)) writer_->append(f->view());
      else {
        const Snapshot& s = std::get<Snapshot>(item);
        writer_->append_particles(s.time, s.step, s.particles);
      }
    } catch (...) {
      failed = std::current_exception();
    }
    if (!failed) add_to_sidecar(item);
    lock.lock();
    if (failed) {
      // The file keeps the state of its last successful flush: nothing more
      // reaches it (and HDF5's close at exit does not retry the failed one,
      // which crashed it).
      writer_->abandon();
      failure_ = failed;
      queue_.clear();
      changed_.notify_all();
      return;  // nothing more is written after a failure
    }
    (std::holds_alternative<OwnedFrame>(queue_.front()) ? frames_written_ : snapshots_written_)++;
    queue_.pop_front();
    changed_.notify_all();
  }
}

void SessionWriterThread::add_to_sidecar(const Item& item) {
  if (!sidecar_) return;
  if (const auto* f = std::get_if<OwnedFrame>(&item)) sidecar_->add_frame(f->view());
  else if (const auto* s = std::get_if<Snapshot>(&item)) sidecar_->add_snapshot(s->time, s->particles);
}

void SessionWriterThread::stop_and_join() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SessionWriterThread::rethrow_failure() {
  std::exception_ptr failed;
  {
    std::lock_guard lock(mutex_);
    failed = failure_;
  }
  if (failed) std::rethrow_exception(failed);
}

void SessionWriterThread::close() {
  if (closed_) return;
  closed_ = true;
  stop_and_join();
  rethrow_failure();
  writer_->close();
}

XdmfSidecar SessionWriterThread::finish_sidecar() {
  if (thread_.joinable()) throw std::logic_error("finish_sidecar() before close()");
  if (!sidecar_) throw std::logic_error("finish_sidecar(): no sidecar (none asked for, or finished already)");
  const std::unique_ptr<LiveSidecar> sidecar = std::move(sidecar_);
  return sidecar->finish();
}

bool SessionWriterThread::failed() const {
  std::lock_guard lock(mutex_);
  return failure_ != nullptr;
}

long SessionWriterThread::frames() const {
  std::lock_guard lock(mutex_);
  return frames_written_;
}

long SessionWriterThread::snapshots() const {
  std::lock_guard lock(mutex_);
  return snapshots_written_;
}

}  // namespace granflow
