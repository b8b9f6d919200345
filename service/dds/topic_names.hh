// The topics of one unit (one silo), named after ROS 2's DDS mapping so ROS
// tools see them: rt/granflow/<unit>/<suffix> (DESIGN.md §4).
#pragma once

#include <string>

namespace granflow::dds {

/// The topics of a unit.
enum class TopicKind {
  command,    ///< cmd/boundary: BoundaryCommand, operator -> daemon
  ack,        ///< ack/boundary: CommandAck, one per command
  state,      ///< state/boundary: BoundaryState, transient-local
  fields,     ///< fields: FieldFrame
  particles,  ///< particles: ParticleFrame, best effort
  status,     ///< status: Status, transient-local
  replay_command,  ///< cmd/replay: ReplayCommand, operator -> granreplay
  replay_ack,      ///< ack/replay: ReplayAck, one per replay command
};

/// "rt/granflow/<unit>/cmd/boundary" etc.
std::string topic_name(const std::string& unit, TopicKind kind);

/// The IDL type name carried on a topic, e.g. "granflow::FieldFrame".
const char* type_name(TopicKind kind);

/// Throws ConfigError unless `unit` is 1..64 characters of [A-Za-z0-9_]
/// starting with a letter (a valid ROS 2 name token).
void validate_unit_name(const std::string& unit);

/// Throws ConfigError unless 0 <= domain <= 232 (Fast DDS's port mapping limit).
void validate_domain_id(int domain);

}  // namespace granflow::dds
