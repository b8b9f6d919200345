// DaemonMetrics: granflowd --metrics HOST:PORT, the Prometheus text format at
// http://HOST:PORT/metrics (prometheus-cpp's exposer, its own threads), every
// name prefixed granflow_ and labelled unit="<unit>" (docs/daemon.md,
// "Metrics"). The loop updates them from each Status it publishes and from
// each command it answers; a scrape reads the values, it never waits for the
// loop.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/registry.h>

#include "granflow.h"

namespace granflow {

class DaemonMetrics {
 public:
  /// Serves /metrics on `endpoint`: "HOST:PORT", or "PORT" (then 127.0.0.1).
  /// Throws ConfigError for a malformed endpoint or one that cannot be bound.
  DaemonMetrics(const std::string& endpoint, const std::string& unit);
  ~DaemonMetrics();

  /// The port it listens on (the one asked for, or the kernel's pick for port 0).
  int port() const;

  /// Gauges and counters from a Status the daemon published; `recording_bytes`
  /// is the size of the recording's current file (0 without one).
  void observe(const granflow::Status& status, double recording_bytes);
  /// One answered command: accepted, or rejected by `rule` (judge_command's rule names).
  void command(bool accepted, const std::string& rule);

 private:
  /// Raises `c` to `total` (a Status carries totals; a RESET restarts the model's, so a drop counts from 0).
  static void raise_to(prometheus::Counter& c, double total, double& last);

  std::string unit_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  prometheus::Gauge *real_time_factor_, *sim_time_, *particles_, *recording_bytes_;
  prometheus::Family<prometheus::Counter>* phase_seconds_;
  prometheus::Family<prometheus::Counter>* commands_;
  prometheus::Family<prometheus::Gauge>* health_;
  prometheus::Family<prometheus::Gauge>* recording_;
  prometheus::Counter *continuum_steps_, *discrete_steps_, *discharged_, *frames_published_, *frames_skipped_,
      *recorded_frames_;
  /// The totals of the last Status, per counter.
  std::map<const prometheus::Counter*, double> last_;
};

}  // namespace granflow
