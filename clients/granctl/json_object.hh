// JsonObject: builds one JSON object, keys in insertion order (granctl's
// --json output). Non-finite numbers are written as null.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace granflow::granctl {

/// `s` as a JSON string literal (quotes, backslashes and control characters escaped).
std::string json_quote(std::string_view s);

/// `v` as a JSON number (shortest round-trip form), or null if not finite.
std::string json_number(double v);

class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, std::uint64_t value);
  JsonObject& add(std::string_view key, int value);
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add_null(std::string_view key);
  /// `json` must already be valid JSON (an object, an array).
  JsonObject& add_raw(std::string_view key, std::string_view json);
  /// The object, one line: {"key": value, ...}
  std::string str() const { return "{" + body_ + "}"; }

 private:
  JsonObject& add_member(std::string_view key, std::string_view json);
  std::string body_;
};

}  // namespace granflow::granctl
