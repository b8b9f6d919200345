#include "granctl/connection.hh"

#include <unistd.h>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fmt/format.h>

#include "dds/transport_config.hh"

namespace granflow::granctl {

std::string command_source() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "unknown");
  return fmt::format("granctl@{}:{}", host, static_cast<long>(getpid()));
}

void route_dds_log_to_stderr() {
  using eprosima::fastdds::dds::Log;
  Log::ClearConsumers();
  auto consumer = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
  consumer->stderr_threshold(Log::Kind::Error);
  Log::RegisterConsumer(std::move(consumer));
  Log::SetVerbosity(Log::Kind::Error);
}

std::unique_ptr<dds::Participant> open_participant(const GranctlOptions& options) {
  dds::TransportConfig config;
  if (!options.dds_config.empty()) {
    config = dds::read_transport_config(options.dds_config);
  } else {
    // A shared-memory segment holds what its participant sends: granctl sends
    // only small commands (frames it receives sit in the daemon's segment),
    // and preparing the default 64 MiB took ~0.8 s of every granctl run.
    config.shm_segment_bytes = granctl_shm_segment_bytes;
  }
  return std::make_unique<dds::Participant>(options.domain, command_source(), config);
}

}  // namespace granflow::granctl
