#include "dds/transport_config.hh"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>

#include "model/errors.hh"

namespace granflow::dds {

namespace {

bool is_ipv4(const std::string& text) {
  in_addr address{};
  return inet_pton(AF_INET, text.c_str(), &address) == 1;
}

std::vector<std::string> string_list(const toml::node& node, const std::string& where) {
  const auto* array = node.as_array();
  if (!array) throw ConfigError(fmt::format("{}: must be an array of strings", where));
  std::vector<std::string> out;
  for (const auto& element : *array) {
    const auto* text = element.as_string();
    if (!text) throw ConfigError(fmt::format("{}: must be an array of strings", where));
    out.push_back(text->get());
  }
  return out;
}

/// The [dds.security] table: every file named, each path made absolute
/// against `base` (the TOML file's directory).
SecurityFiles security_files(const toml::node& node, const std::filesystem::path& base, const std::string& where) {
  const auto* table = node.as_table();
  if (!table) throw ConfigError(where + ": must be a table ([dds.security])");
  const auto& keys = security_file_keys();
  SecurityFiles files;
  for (const auto& [key, value] : *table) {
    const std::string name(key.str());
    if (std::find(keys.begin(), keys.end(), name) == keys.end())
      throw ConfigError(fmt::format("{}.{}: unknown key (known: {})", where, name, fmt::join(keys, ", ")));
    const auto path = value.value<std::string>();
    if (!path || !value.is_string() || path->empty())
      throw ConfigError(fmt::format("{}.{}: must be a file name", where, name));
    security_file(files, name) = (base / *path).lexically_normal().string();
  }
  for (const auto& key : keys)
    if (security_file(files, key).empty())
      throw ConfigError(fmt::format("{}: missing key {} (DDS-Security needs all of: {})", where, key, fmt::join(keys, ", ")));
  return files;
}

}  // namespace

void validate(const TransportConfig& config) {
  for (const auto& address : config.interfaces)
    if (!is_ipv4(address)) throw ConfigError(fmt::format("dds.interfaces: '{}' is not an IPv4 address", address));
  for (const auto& address : config.discovery_peers)
    if (!is_ipv4(address)) throw ConfigError(fmt::format("dds.discovery_peers: '{}' is not an IPv4 address", address));
  if (config.participant_slots < 1 || config.participant_slots > 120)
    throw ConfigError(fmt::format("dds.participant_slots: {} is outside 1..120", config.participant_slots));
  if (config.shared_memory && config.shm_segment_bytes < (1u << 20))
    throw ConfigError("dds.shm_segment_mib: must be at least 1");
  if (config.security.enabled()) check_security_files(config.security);
}

TransportConfig read_transport_config(const std::string& path) {
  toml::table file;
  try {
    file = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  TransportConfig config;
  const auto dds = file["dds"];
  if (!dds) throw ConfigError(fmt::format("{}: no [dds] table", path));
  if (!dds.is_table()) throw ConfigError(fmt::format("{}: dds must be a table", path));
  for (const auto& [key, value] : *dds.as_table()) {
    const std::string name(key.str());
    const std::string where = fmt::format("{}: dds.{}", path, name);
    if (name == "interfaces") {
      config.interfaces = string_list(value, where);
    } else if (name == "discovery_peers") {
      config.discovery_peers = string_list(value, where);
    } else if (name == "participant_slots") {
      const auto slots = value.value<int64_t>();
      if (!slots || *slots < 1 || *slots > 120) throw ConfigError(where + ": must be an integer in 1..120");
      config.participant_slots = static_cast<std::uint32_t>(*slots);
    } else if (name == "shm_segment_mib") {
      const auto mib = value.value<int64_t>();
      if (!mib || *mib < 1 || *mib > 2048) throw ConfigError(where + ": must be an integer in 1..2048");
      config.shm_segment_bytes = static_cast<std::uint32_t>(*mib) << 20;
    } else if (name == "shared_memory") {
      const auto on = value.value<bool>();
      if (!on || !value.is_boolean()) throw ConfigError(where + ": must be true or false");
      config.shared_memory = *on;
    } else if (name == "profiles_file") {
      const auto file_name = value.value<std::string>();
      if (!file_name) throw ConfigError(where + ": must be a string");
      config.profiles_file = *file_name;
    } else if (name == "security") {
      config.security = security_files(value, std::filesystem::absolute(path).parent_path(), where);
    } else {
      throw ConfigError(fmt::format("{}: unknown key (known: interfaces, discovery_peers, participant_slots, "
                                    "shm_segment_mib, shared_memory, profiles_file, security)", where));
    }
  }
  try {
    validate(config);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", path, e.what()));
  }
  return config;
}

}  // namespace granflow::dds
