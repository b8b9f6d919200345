// Cutting an HDF5 file off after a failed write (a full disk, a file-size
// limit), so that nothing more reaches it and nothing crashes later.
//
// Closing a file whose writes failed fails too (the close flushes), and HDF5
// 1.10 crashes closing such a file a second time: in the C++ destructors, or
// in H5close at process exit (`granflow run` under a file-size limit ended in
// SIGSEGV instead of exit 74). abandon_hdf5_file() points the file descriptor
// HDF5 holds (its default sec2 driver) at /dev/null, so nothing HDF5 still has
// to write reaches the file, which keeps the state of its last successful
// flush; then it closes the file. That close can fail all the same (it may
// truncate to the allocated end, which /dev/null refuses): the file's object
// is then leaked, never closed again by its destructor, and since HDF5's
// cleanup at exit would retry the close and crash, a program that abandoned a
// file ends through exit_without_hdf5_cleanup_if_abandoned().
#pragma once

#include <functional>
#include <memory>

#include <H5Cpp.h>

namespace granflow {

/// Cuts `file` off as above: `close_objects` first closes what is still open in
/// it (datasets: their last writes vanish), then the file is closed, or leaked
/// (`file` released) if that fails. Never throws.
void abandon_hdf5_file(std::unique_ptr<H5::H5File>& file, const std::function<void()>& close_objects = {});

/// Closes `file`. A close that fails (it flushes, and extends or truncates the
/// file to its allocated end: a full disk or a file-size limit can refuse it
/// even after a successful flush) leaks the object, never closed again, marks
/// the process as having abandoned a file, and rethrows.
void close_hdf5_file(std::unique_ptr<H5::H5File>& file);

/// Whether this process abandoned a file (or leaked one whose close failed).
bool hdf5_files_abandoned();

/// If a file was abandoned: runs `flush_logs`, flushes stdio and ends the
/// process with `code` at once (std::_Exit), before HDF5's cleanup at exit can
/// touch the abandoned files. Call it where main() returns, once everything
/// else is closed. Otherwise returns.
void exit_without_hdf5_cleanup_if_abandoned(int code, const std::function<void()>& flush_logs = {});

}  // namespace granflow
