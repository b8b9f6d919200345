// run_forked: a test body run in a forked child process, so that what it sets
// up (a file-size limit, HDF5's state, a crash) stays there.
#pragma once

#include <functional>

namespace granflow::test {

/// How the child ends after `body` returns its exit code.
enum class ChildExit {
  immediately,        ///< _exit: no exit handlers (HDF5's cleanup does not run)
  with_exit_handlers  ///< std::exit: atexit handlers and static destructors run
};

/// Runs `body` in a child (stdout flushed first); returns the child's exit
/// code, or 128 + the signal that killed it, or -1 if it could not be forked.
int run_forked(const std::function<int()>& body, ChildExit how = ChildExit::immediately);

}  // namespace granflow::test
