// Connection: granctl's DDS participant on the daemon's domain, with the
// loopback-only transports of docs/dds.md (or the --dds-config network),
// named after this process's command source, plus the deadline every wait
// of one invocation shares (--timeout).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "dds/participant.hh"
#include "granctl/granctl_options.hh"

namespace granflow::granctl {

/// The end of the waits of one invocation: --timeout seconds after start.
class Deadline {
 public:
  explicit Deadline(double seconds)
      : end_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds))) {}
  bool expired() const { return std::chrono::steady_clock::now() >= end_; }
  /// Seconds left, >= 0.
  double remaining() const {
    return std::max(0.0, std::chrono::duration<double>(end_ - std::chrono::steady_clock::now()).count());
  }

 private:
  std::chrono::steady_clock::time_point end_;
};

/// "granctl@<host>:<pid>": who sends this process's commands (unique among
/// the processes running at once; seq numbers make it unique over time).
std::string command_source();


/// Opens the participant for `options`: UDP on 127.0.0.1 without shared
/// memory by default, the --dds-config network when given. Throws
/// ConfigError for a bad config file.
std::unique_ptr<dds::Participant> open_participant(const GranctlOptions& options);

}  // namespace granflow::granctl
