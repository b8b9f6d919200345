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
std::atomic<bool> any_abandoned{false};
}  // namespace

bool hdf5_files_abandoned() { return any_abandoned.load(); }

void exit_without_hdf5_cleanup_if_abandoned(int code, const std::function<void()>& flush_logs) {
  if (!hdf5_files_abandoned()) return;
  if (flush_logs) flush_logs();
  std::fflush(nullptr);
  std::_Exit(code);
}

void close_hdf5_file(std::unique_ptr<H5::H5File>& file) {
  try {
    file->close();
  } catch (...) {
    any_abandoned.store(true);
    (void)file.release();  // never closed again by its destructor
    throw;
  }
}

void abandon_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects) {
  any_abandoned.store(true);
  const std::string failure = last_hdf5_error();  // what is being reported, not this cleanup's errors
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
    close_hdf5_file(file);  // can fail all the same: /dev/null refuses the truncation to the allocated end
  } catch (const H5::Exception&) {
  }
  restore_hdf5_error(failure);
}

}  // namespace granflow
