// ServiceNotifier: granflowd's messages to systemd (sd_notify, libsystemd;
// deploy/systemd/granflowd@.service, Type=notify): READY=1 once the daemon
// serves (model built, first Status and BoundaryState published), WATCHDOG=1
// from the step loop at a quarter of WatchdogSec=, STOPPING=1 when a stop was
// asked. Without NOTIFY_SOCKET in the environment (not started by systemd)
// every call does nothing; without WATCHDOG_USEC (no WatchdogSec=) there are
// no watchdog pings.
#pragma once

#include <chrono>
#include <string>

namespace granflow {

class ServiceNotifier {
 public:
  using Clock = std::chrono::steady_clock;

  /// Reads NOTIFY_SOCKET and the watchdog interval (WATCHDOG_USEC/WATCHDOG_PID) of this process.
  ServiceNotifier();

  bool enabled() const { return enabled_; }
  /// The watchdog interval systemd asked for; zero without one.
  Clock::duration watchdog_interval() const { return watchdog_; }

  /// READY=1 (once) with a STATUS= line.
  void ready(const std::string& status);
  /// WATCHDOG=1 if a quarter of the watchdog interval has passed since the last one.
  void watchdog(Clock::time_point now);
  /// STOPPING=1 (once) with a STATUS= line.
  void stopping(const std::string& status);

 private:
  void notify(const std::string& message);

  bool enabled_ = false;
  Clock::duration watchdog_{};
  Clock::time_point last_ping_{};
  bool ready_sent_ = false, stopping_sent_ = false;
};

}  // namespace granflow
