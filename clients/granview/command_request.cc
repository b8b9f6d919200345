#include "granview/command_request.hh"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "model/errors.hh"

namespace granflow::granview {

namespace {

double number(const nlohmann::json& body, const char* key, bool required) {
  const auto it = body.find(key);
  if (it == body.end()) {
    if (required) throw DataError(fmt::format("\"{}\" is required for this kind", key));
    return 0;
  }
  if (!it->is_number()) throw DataError(fmt::format("\"{}\" must be a number", key));
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw DataError(fmt::format("\"{}\" must be finite", key));
  return v;
}

}  // namespace

granflow::BoundaryCommand parse_command_request(const std::string& text) {
  const nlohmann::json body = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) throw DataError("the body is not valid JSON");
  if (!body.is_object()) throw DataError("the body must be a JSON object");
  const auto kind = body.find("kind");
  if (kind == body.end() || !kind->is_string()) throw DataError("\"kind\" (a string) is required");
  const std::string k = kind->get<std::string>();

  granflow::BoundaryCommand c;
  c.push_speed(0);
  c.orifice_width(0);
  const char* allowed = nullptr;  // the one number key this kind takes
  if (k == "orifice_open") {
    c.kind(granflow::ORIFICE_OPEN);
    c.orifice_width(number(body, "width", false));
    allowed = "width";
  } else if (k == "orifice_close") {
    c.kind(granflow::ORIFICE_CLOSE);
  } else if (k == "push") {
    c.kind(granflow::SET_PUSH_SPEED);
    c.push_speed(number(body, "speed", true));
    allowed = "speed";
  } else if (k == "pause") {
    c.kind(granflow::PAUSE);
  } else if (k == "resume") {
    c.kind(granflow::RESUME);
  } else if (k == "reset") {
    c.kind(granflow::RESET);
  } else {
    throw DataError(fmt::format("unknown kind \"{}\" (orifice_open, orifice_close, push, pause, resume, reset)",
                                k.size() > 40 ? k.substr(0, 40) + "..." : k));
  }
  for (const auto& [key, value] : body.items())
    if (key != "kind" && (!allowed || key != allowed))
      throw DataError(fmt::format("unknown key \"{}\" for kind {}", key.size() > 40 ? key.substr(0, 40) + "..." : key, k));
  return c;
}

}  // namespace granflow::granview
