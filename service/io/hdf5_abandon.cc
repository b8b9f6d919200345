#include "io/hdf5_abandon.hh"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <fcntl.h>
#include <unistd.h>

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

void abandon_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects) {
  any_abandoned.store(true);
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
    file->close();
  } catch (const H5::Exception&) {
    // The close can fail all the same (it may truncate the file to its
    // allocated end, which /dev/null refuses): the object is leaked, so its
    // destructor never closes it a second time.
    (void)file.release();
  }
}

}  // namespace granflow
