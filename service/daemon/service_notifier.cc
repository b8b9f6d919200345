#include "daemon/service_notifier.hh"

#include <cstdlib>

#include <systemd/sd-daemon.h>

#include "run/logging.hh"

namespace granflow {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket && *socket;
  if (!enabled_) return;
  uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_ = std::chrono::microseconds(usec);
  logger("daemon")->info("systemd notification socket {}{}", socket,
                         watchdog_.count() > 0
                             ? ", watchdog every " + std::to_string(usec / 1000) + " ms"
                             : std::string(", no watchdog"));
}

void ServiceNotifier::notify(const std::string& message) {
  if (!enabled_) return;
  const int rc = sd_notify(0, message.c_str());
  if (rc < 0) logger("daemon")->warn("sd_notify({}) failed: error {}", message.substr(0, message.find('\n')), -rc);
}

void ServiceNotifier::ready(const std::string& status) {
  if (ready_sent_) return;
  ready_sent_ = true;
  notify("READY=1\nSTATUS=" + status);
  last_ping_ = Clock::now();
}

void ServiceNotifier::watchdog(Clock::time_point now) {
  if (!enabled_ || watchdog_.count() == 0 || now - last_ping_ < watchdog_ / 4) return;
  last_ping_ = now;
  notify("WATCHDOG=1");
}

void ServiceNotifier::stopping(const std::string& status) {
  if (stopping_sent_) return;
  stopping_sent_ = true;
  notify("STOPPING=1\nSTATUS=" + status);
}

}  // namespace granflow
