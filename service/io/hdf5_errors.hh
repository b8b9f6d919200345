// HDF5 failures as exceptions: HDF5's automatic printing of its error stack is
// replaced by a handler that keeps the stack's text, quietly, so a failing call
// can be reported as one OutputError naming the file and the cause.
#pragma once

#include <string>
#include <string_view>

#include <H5Cpp.h>

#include "model/errors.hh"

namespace granflow {

/// Installs the quiet, capturing handler for the calling thread (later calls on it do nothing).
void install_hdf5_error_handler();

/// Text of the last HDF5 error stack seen by the handler on this thread (the failing
/// API call and its innermost cause), or "" if none.
std::string last_hdf5_error();

/// Forgets the last error text (so a later report is not a stale one).
void clear_hdf5_error();

/// Puts back a text last_hdf5_error() returned (after cleanup calls whose own
/// errors must not replace the failure being reported).
void restore_hdf5_error(std::string text);

/// Runs `f`; an H5::Exception from it becomes OutputError "<path>: <what>: <cause>".
template <class F>
auto hdf5_guard(const std::string& path, std::string_view what, F&& f) -> decltype(f()) {
  clear_hdf5_error();
  try {
    return f();
  } catch (const H5::Exception& e) {
    std::string cause = last_hdf5_error();
    if (cause.empty()) cause = e.getFuncName() + ": " + e.getDetailMsg();
    throw OutputError(path + ": " + std::string(what) + ": " + cause);
  }
}

/// As hdf5_guard, for reading an input file: the error is DataError (exit 65).
template <class F>
auto hdf5_read_guard(const std::string& path, std::string_view what, F&& f) -> decltype(f()) {
  try {
    return hdf5_guard(path, what, std::forward<F>(f));
  } catch (const OutputError& e) {
    throw DataError(e.what());
  }
}

}  // namespace granflow
