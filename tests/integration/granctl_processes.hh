// granctl as a child process of a test, run to completion and timed (it
// inherits the test's private network namespace). Background processes (a
// daemon, a granctl to kill): support/child_process.hh.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "support/process.hh"

namespace granflow::test {

struct TimedResult {
  ProcessResult result;
  double seconds = 0;  ///< wall time of the run
};

/// Runs build/bin/granctl with `args`, timed.
inline TimedResult granctl(std::vector<std::string> args) {
  args.insert(args.begin(), GRANCTL_BIN);
  const auto start = std::chrono::steady_clock::now();
  TimedResult r;
  r.result = run_process(args);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

/// The usual leading granctl options for a test: its unit, its domain, a timeout.
inline std::vector<std::string> granctl_args(const std::string& unit, int domain, double timeout,
                                             std::vector<std::string> rest) {
  std::vector<std::string> args{"--unit", unit, "--domain", std::to_string(domain), "--timeout",
                                std::to_string(timeout)};
  args.insert(args.end(), rest.begin(), rest.end());
  return args;
}

}  // namespace granflow::test
