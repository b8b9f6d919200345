// The programs the integration tests run: the real build/bin/granflow and
// `python3 -c` (an independent reader of its JSON output).
#pragma once

#include <string>
#include <vector>

#include "support/process.hh"

namespace granflow::test {

/// Runs build/bin/granflow with `args`.
inline ProcessResult granflow(std::vector<std::string> args) {
  args.insert(args.begin(), GRANFLOW_BIN);
  return run_process(args);
}

/// Runs `python3 -c code args...`; exit 0 when its asserts hold.
inline ProcessResult python(const std::string& code, std::vector<std::string> args) {
  args.insert(args.begin(), {PYTHON3, "-c", code});
  return run_process(args);
}

}  // namespace granflow::test
