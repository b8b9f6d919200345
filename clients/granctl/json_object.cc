#include "granctl/json_object.hh"

#include <fmt/format.h>

#include <cmath>

namespace granflow::granctl {

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        else out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

JsonObject& JsonObject::add_member(std::string_view key, std::string_view json) {
  if (!body_.empty()) body_ += ", ";
  body_ += json_quote(key);
  body_ += ": ";
  body_ += json;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, std::string_view value) { return add_member(key, json_quote(value)); }
JsonObject& JsonObject::add(std::string_view key, double value) { return add_member(key, json_number(value)); }
JsonObject& JsonObject::add(std::string_view key, std::uint64_t value) { return add_member(key, fmt::format("{}", value)); }
JsonObject& JsonObject::add(std::string_view key, int value) { return add_member(key, fmt::format("{}", value)); }
JsonObject& JsonObject::add(std::string_view key, bool value) { return add_member(key, value ? "true" : "false"); }
JsonObject& JsonObject::add_null(std::string_view key) { return add_member(key, "null"); }
JsonObject& JsonObject::add_raw(std::string_view key, std::string_view json) { return add_member(key, json); }

}  // namespace granflow::granctl
