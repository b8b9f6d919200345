// ChildProcess: a program started in the background (a daemon under test),
// with its stdout and stderr going to files, that a test can signal, wait
// for with a timeout, and measure (CPU seconds from /proc).
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "support/temp_dir.hh"

namespace granflow::test {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with arguments argv[1..]; stdin is /dev/null.
  /// `env`: "NAME=value" entries added to (or replacing in) this process's environment.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});
  /// Kills (SIGKILL) and reaps the child if it is still running.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig);
  /// Waits up to `seconds` for the child to exit: its exit status (128 +
  /// signal if killed), or nullopt if it is still running.
  std::optional<int> wait_for(double seconds);
  bool running();
  /// User + system CPU seconds the child has used so far (/proc/PID/stat).
  double cpu_seconds() const;
  std::string out() const;  ///< stdout so far
  std::string err() const;  ///< stderr so far

 private:
  TempDir tmp_;
  std::string out_path_, err_path_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace granflow::test
