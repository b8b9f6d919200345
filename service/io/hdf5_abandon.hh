// Closing HDF5 files that may fail to close (a full disk, a file-size limit),
// so that a failure is reported and nothing crashes later.
//
// A file whose writes failed fails to close too (the close flushes, and
// extends or truncates the file to its allocated end, which a full disk or a
// file-size limit can refuse even after a successful flush), and HDF5 1.10
// crashes closing such a file a second time: in the C++ destructors, or in
// H5close at process exit (`granflow run` under a file-size limit ended in
// SIGSEGV instead of exit 74). So:
// - flush_and_close_hdf5_file() flushes first: a flush that fails leaves the
//   file whole enough to be cut off;
// - abandon_hdf5_file() cuts a file off: the file descriptor HDF5 holds (its
//   default sec2 driver) is pointed at /dev/null, so nothing HDF5 still has to
//   write reaches the file, which keeps the state of its last successful
//   flush; then the file is closed;
// - close_hdf5_file() leaks a file whose close failed (the object is never
//   destroyed, so never closed again) and marks the process, which must then
//   end through exit_without_hdf5_cleanup_if_leaked() so that HDF5's cleanup
//   at exit does not retry the close.
#pragma once

#include <functional>
#include <memory>

#include <H5Cpp.h>

namespace granflow {

/// Closes `file`. If the close fails: leaks the object (`file` released),
/// marks the process (hdf5_files_leaked()) and rethrows.
void close_hdf5_file(std::unique_ptr<H5::H5File>& file);

/// Cuts `file` off as above: `close_objects` first closes what is still open in
/// it (datasets: their last writes vanish), then the file is closed (leaked if
/// even that fails). Keeps the thread's last HDF5 error text (the failure being
/// reported, not this cleanup's). Never throws.
void abandon_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects = {});

/// Flushes `file`, then closes `close_objects` and the file. A failed flush
/// abandons the file; a failed close leaks it; either rethrows.
void flush_and_close_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects = {});

/// Whether this process leaked a file whose close failed.
bool hdf5_files_leaked();

/// If a file was leaked: runs `flush_logs`, flushes stdio and ends the process
/// with `code` at once (std::_Exit), before HDF5's cleanup at exit can retry
/// the failed close. Call it where main() returns, once everything else is
/// closed (it skips static destructors). Otherwise returns.
void exit_without_hdf5_cleanup_if_leaked(int code, const std::function<void()>& flush_logs = {});

}  // namespace granflow
