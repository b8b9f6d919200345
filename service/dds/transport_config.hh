// TransportConfig: which network a DDS participant may use. The default is
// this machine only (shared memory + UDPv4 on 127.0.0.1, unicast discovery
// on 127.0.0.1): nothing leaves the host unless a deployment names its
// interfaces. Read from a TOML file (docs/dds.md) or built by the programs'
// --dds-* options.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dds/security_files.hh"

namespace granflow::dds {

struct TransportConfig {
  /// IPv4 addresses of the interfaces UDP may use; empty = 127.0.0.1 only.
  std::vector<std::string> interfaces;
  /// Unicast discovery peers (IPv4 addresses). Empty = multicast discovery
  /// on the allowed interfaces (plant networks); the default is 127.0.0.1.
  std::vector<std::string> discovery_peers{"127.0.0.1"};
  /// Participant ids probed on each discovery peer: the most participants
  /// (daemons, granctl, dashboards) one host runs on a domain.
  std::uint32_t participant_slots = 32;
  /// Shared-memory segment per participant, bytes (a seed-silo FieldFrame is 74 kB; 1.5 MB with 20 y layers).
  std::uint32_t shm_segment_bytes = 64u << 20;
  /// Whether to use shared memory at all (same-host peers).
  bool shared_memory = true;
  /// Optional Fast DDS XML profiles file (QoS); it can never turn the
  /// built-in transports back on: transports are always set from this config.
  std::string profiles_file;
  /// DDS-Security ([dds.security]): authenticated, access-controlled and
  /// encrypted participants when set; off by default.
  SecurityFiles security;
};

/// Reads a TransportConfig from a TOML file with a [dds] table
/// (keys interfaces, discovery_peers, participant_slots, shm_segment_mib,
/// shared_memory, profiles_file) and an optional [dds.security] table (all
/// six files of SecurityFiles; relative paths are relative to the TOML file's
/// directory). Throws ConfigError naming file, key and problem.
TransportConfig read_transport_config(const std::string& path);

/// Checks the values (IPv4 literals, slots 1..120, segment >= 1 MiB) and,
/// when security is set, its files (check_security_files); throws
/// ConfigError saying what is wrong.
void validate(const TransportConfig& config);

}  // namespace granflow::dds
