#include "dds/topic_names.hh"

#include <fmt/format.h>

#include <cctype>

#include "model/errors.hh"

namespace granflow::dds {

std::string topic_name(const std::string& unit, TopicKind kind) {
  const char* suffix = "";
  switch (kind) {
    case TopicKind::command: suffix = "cmd/boundary"; break;
    case TopicKind::ack: suffix = "ack/boundary"; break;
    case TopicKind::state: suffix = "state/boundary"; break;
    case TopicKind::fields: suffix = "fields"; break;
    case TopicKind::particles: suffix = "particles"; break;
    case TopicKind::status: suffix = "status"; break;
    case TopicKind::replay_command: suffix = "cmd/replay"; break;
    case TopicKind::replay_ack: suffix = "ack/replay"; break;
  }
  return fmt::format("rt/granflow/{}/{}", unit, suffix);
}

const char* type_name(TopicKind kind) {
  switch (kind) {
    case TopicKind::command: return "granflow::BoundaryCommand";
    case TopicKind::ack: return "granflow::CommandAck";
    case TopicKind::state: return "granflow::BoundaryState";
    case TopicKind::fields: return "granflow::FieldFrame";
    case TopicKind::particles: return "granflow::ParticleFrame";
    case TopicKind::status: return "granflow::Status";
    case TopicKind::replay_command: return "granflow::ReplayCommand";
    case TopicKind::replay_ack: return "granflow::ReplayAck";
  }
  return "";
}

void validate_unit_name(const std::string& unit) {
  bool ok = !unit.empty() && unit.size() <= 64 && std::isalpha(static_cast<unsigned char>(unit[0]));
  for (const char c : unit) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok)
    throw ConfigError(fmt::format("unit '{}': must be 1-64 letters, digits or '_', starting with a letter", unit));
}

void validate_domain_id(int domain) {
  if (domain < 0 || domain > 232) throw ConfigError(fmt::format("domain {}: must be in 0..232", domain));
}

}  // namespace granflow::dds
