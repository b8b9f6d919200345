#include "granctl/connection.hh"

#include <unistd.h>

#include <fmt/format.h>

#include "dds/transport_config.hh"

namespace granflow::granctl {

std::string command_source() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "unknown");
  return fmt::format("granctl@{}:{}", host, static_cast<long>(getpid()));
}

std::unique_ptr<dds::Participant> open_participant(const GranctlOptions& options) {
  dds::TransportConfig config;
  if (!options.dds_config.empty()) {
    config = dds::read_transport_config(options.dds_config);
  } else {
    // UDP on loopback only, no shared memory: granctl is short-lived and may
    // be killed, and a later granctl that reuses a killed one's participant
    // id (hence its shared-memory port) was never reached by the daemon,
    // which kept writing into the dead process's port (Fast DDS 2.9; seen
    // as a missing ack and no status). Without shared memory granctl also
    // starts faster and leaves nothing in /dev/shm when killed.
    config.shared_memory = false;
  }
  return std::make_unique<dds::Participant>(options.domain, command_source(), config);
}

}  // namespace granflow::granctl
