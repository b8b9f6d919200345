// Child processes for the granctl tests: granctl run to completion (with its
// wall time), and processes that run in the background (a daemon, a granctl
// to kill) with their output in files. All inherit the test's private
// network namespace.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/process.hh"
#include "support/temp_dir.hh"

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

/// A child process running in the background; killed (SIGKILL) and reaped
/// when it goes away if still running.
class BackgroundProcess {
 public:
  explicit BackgroundProcess(const std::vector<std::string>& argv, const std::string& cwd = "")
      : tmp_(std::make_unique<TempDir>()), out_(tmp_->file("stdout")), err_(tmp_->file("stderr")) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int in = open("/dev/null", O_RDONLY);
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (in < 0 || out < 0 || err < 0) _exit(127);
      dup2(in, 0);
      dup2(out, 1);
      dup2(err, 2);
      if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~BackgroundProcess() {
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  pid_t pid() const { return pid_; }
  void send(int signal) const { kill(pid_, signal); }

  /// Its exit code (128 + signal if killed) once it ended within `seconds`, else nullopt.
  std::optional<int> wait_for(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!exit_code_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() >= end) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return exit_code_;
  }
  bool running() { return !wait_for(0); }

  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  std::unique_ptr<TempDir> tmp_;
  std::string out_, err_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace granflow::test
