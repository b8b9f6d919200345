#include "daemon/daemon_metrics.hh"

#include <exception>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow {

namespace {

/// "HOST:PORT" from `endpoint` ("PORT" alone: loopback).
std::string bind_address(const std::string& endpoint) {
  const std::string address = endpoint.find(':') == std::string::npos ? "127.0.0.1:" + endpoint : endpoint;
  const size_t colon = address.rfind(':');
  const std::string port = address.substr(colon + 1);
  if (colon == 0 || port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535)
    throw ConfigError(fmt::format("--metrics '{}': expected HOST:PORT or PORT (e.g. 127.0.0.1:9464)", endpoint));
  return address;
}

constexpr const char* kHealthStates[] = {"ok", "lagging", "idle", "paused", "failed"};
constexpr const char* kRecordingStates[] = {"off", "recording", "failed"};

}  // namespace

DaemonMetrics::DaemonMetrics(const std::string& endpoint, const std::string& unit)
    : unit_(unit), registry_(std::make_shared<prometheus::Registry>()) {
  const std::string address = bind_address(endpoint);
  try {
    exposer_ = std::make_unique<prometheus::Exposer>(address, /*num_threads=*/1);
  } catch (const std::exception& e) {
    throw ConfigError(fmt::format("--metrics {}: cannot serve there: {}", address, e.what()));
  }
  const prometheus::Labels labels{{"unit", unit_}};
  const auto gauge = [&](const char* name, const char* help) -> prometheus::Gauge& {
    return prometheus::BuildGauge().Name(name).Help(help).Register(*registry_).Add(labels);
  };
  const auto total = [&](const char* name, const char* help) -> prometheus::Counter& {
    return prometheus::BuildCounter().Name(name).Help(help).Register(*registry_).Add(labels);
  };
  real_time_factor_ = &gauge("granflow_real_time_factor",
                             "Measured sim seconds per wall second at the bead size over the last status interval");
  sim_time_ = &gauge("granflow_sim_time_tau", "Sim time of the model, tau = sqrt(d/g)");
  particles_ = &gauge("granflow_particles", "Particles in the container (coupled model; 0 for the continuum alone)");
  recording_bytes_ = &gauge("granflow_recording_bytes", "Size of the recording's current file, bytes");
  continuum_steps_ = &total("granflow_continuum_steps_total", "Continuum steps since the model's start");
  discrete_steps_ = &total("granflow_discrete_steps_total", "Discrete (particle) steps since the model's start");
  discharged_ = &total("granflow_particles_discharged_total", "Particles out through the orifice");
  frames_published_ = &total("granflow_field_frames_published_total", "FieldFrames written to DDS");
  frames_skipped_ = &total("granflow_field_frames_skipped_total",
                           "FieldFrames not sent: the publisher thread was still writing the last one");
  recorded_frames_ = &total("granflow_recorded_frames_total", "Frames flushed to the recording");
  phase_seconds_ = &prometheus::BuildCounter()
                        .Name("granflow_step_phase_seconds_total")
                        .Help("Wall seconds spent in each phase of the step")
                        .Register(*registry_);
  commands_ = &prometheus::BuildCounter()
                   .Name("granflow_commands_total")
                   .Help("Boundary commands answered, by result and the rule a rejected one broke")
                   .Register(*registry_);
  health_ = &prometheus::BuildGauge()
                 .Name("granflow_health")
                 .Help("Health of the model as a state set: 1 for the state it is in, 0 for the others")
                 .Register(*registry_);
  recording_ = &prometheus::BuildGauge()
                    .Name("granflow_recording")
                    .Help("Recording state as a state set: off, recording, failed")
                    .Register(*registry_);
  for (const char* s : kHealthStates) health_->Add({{"unit", unit_}, {"granflow_health", s}});
  for (const char* s : kRecordingStates) recording_->Add({{"unit", unit_}, {"granflow_recording", s}});
  commands_->Add({{"unit", unit_}, {"result", "accepted"}, {"reason", ""}});
  exposer_->RegisterCollectable(registry_);
}

DaemonMetrics::~DaemonMetrics() = default;

int DaemonMetrics::port() const {
  const std::vector<int> ports = exposer_->GetListeningPorts();
  return ports.empty() ? -1 : ports.front();
}

void DaemonMetrics::raise_to(prometheus::Counter& c, double total, double& last) {
  c.Increment(total >= last ? total - last : total);
  last = total;
}

void DaemonMetrics::observe(const granflow::Status& s, double recording_bytes) {
  real_time_factor_->Set(s.real_time_factor());
  sim_time_->Set(s.sim_time());
  particles_->Set(static_cast<double>(s.particles()));
  recording_bytes_->Set(recording_bytes);
  raise_to(*continuum_steps_, static_cast<double>(s.continuum_steps()), last_[continuum_steps_]);
  raise_to(*discrete_steps_, static_cast<double>(s.discrete_steps()), last_[discrete_steps_]);
  raise_to(*discharged_, static_cast<double>(s.discharged()), last_[discharged_]);
  raise_to(*frames_published_, static_cast<double>(s.field_frames()), last_[frames_published_]);
  raise_to(*frames_skipped_, static_cast<double>(s.field_frames_skipped()), last_[frames_skipped_]);
  raise_to(*recorded_frames_, static_cast<double>(s.recorded_frames()), last_[recorded_frames_]);
  for (const granflow::PhaseSeconds& p : s.phases()) {
    prometheus::Counter& c = phase_seconds_->Add({{"unit", unit_}, {"phase", p.name()}});
    raise_to(c, p.seconds(), last_[&c]);
  }
  for (const char* state : kHealthStates)
    health_->Add({{"unit", unit_}, {"granflow_health", state}}).Set(s.health() == state ? 1 : 0);
  const std::string recording = s.recording().rfind("recording ", 0) == 0 ? "recording"
                                : s.recording().rfind("failed", 0) == 0   ? "failed"
                                                                          : "off";
  for (const char* state : kRecordingStates)
    recording_->Add({{"unit", unit_}, {"granflow_recording", state}}).Set(recording == state ? 1 : 0);
}

void DaemonMetrics::command(bool accepted, const std::string& rule) {
  commands_->Add({{"unit", unit_}, {"result", accepted ? "accepted" : "rejected"}, {"reason", rule}}).Increment();
}

}  // namespace granflow
