#include "io/hdf5_abandon.hh"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "io/hdf5_errors.hh"

namespace granflow {

namespace {
std::atomic<bool> any_leaked{false};
}  // namespace

bool hdf5_files_leaked() { return any_leaked.load(); }

void exit_without_hdf5_cleanup_if_leaked(int code, const std::function<void()>& flush_logs) {
  if (!hdf5_files_leaked()) return;
  if (flush_logs) flush_logs();
  std::fflush(nullptr);
  std::_Exit(code);
}

void close_hdf5_file(std::unique_ptr<H5::H5File>& file) {
  try {
    file->close();
  } catch (...) {
    any_leaked.store(true);
    (void)file.release();  // never closed again by its destructor
    throw;
  }
}

void abandon_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects) {
  if (!file) return;  // leaked already
  const std::string failure = last_hdf5_error();
  void* handle = nullptr;
  // The sec2 driver hands out its int file descriptor; it now points to
  // /dev/null (writes vanish, no size limit or full disk applies).
  if (H5Fget_vfd_handle(file->getId(), H5P_DEFAULT, &handle) >= 0 && handle) {
    const int fd = *static_cast<int*>(handle);
    const int null_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (null_fd >= 0) {
      ::dup2(null_fd, fd);  // drops the file's last reference
      ::close(null_fd);
    }
  }
  try {
    if (close_objects) close_objects();
  } catch (...) {  // their last writes went to /dev/null
  }
  try {
    close_hdf5_file(file);  // can fail all the same: /dev/null refuses the truncation to the allocated end
  } catch (...) {
  }
  restore_hdf5_error(failure);
}

void flush_and_close_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects) {
  try {
    file->flush(H5F_SCOPE_GLOBAL);
  } catch (...) {
    abandon_hdf5_file(file, close_objects);
    throw;
  }
  if (close_objects) close_objects();
  close_hdf5_file(file);
}

}  // namespace granflow
