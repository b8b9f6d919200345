// run_process: runs a program as a child process and waits for it, with its
// stdout and stderr captured (for the integration tests of the real binaries).
#pragma once

#include <string>
#include <vector>

namespace granflow::test {

struct ProcessResult {
  int exit_code = -1;  ///< exit status, or 128 + signal if the child was killed
  std::string out;     ///< everything it wrote to stdout
  std::string err;     ///< everything it wrote to stderr
};

/// Runs argv[0] (a path) with arguments argv[1..] in working directory `cwd`
/// ("" = the current one). stdin is /dev/null.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd = "");

}  // namespace granflow::test
