#include "dds/command_validation.hh"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace granflow::dds {

std::string kind_name(granflow::CommandKind kind) {
  switch (kind) {
    case granflow::ORIFICE_OPEN: return "orifice_open";
    case granflow::ORIFICE_CLOSE: return "orifice_close";
    case granflow::SET_PUSH_SPEED: return "set_push_speed";
    case granflow::PAUSE: return "pause";
    case granflow::RESUME: return "resume";
    case granflow::RESET: return "reset";
  }
  return fmt::format("unknown({})", static_cast<long>(kind));
}

namespace {

/// Bytes of the UTF-8 sequence at text[i] if it is one printable character
/// (not a C0/C1 control or DEL, no overlong form, surrogate or value past
/// U+10FFFF); 0 otherwise.
std::size_t printable_char_bytes(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return b0 >= 0x20 && b0 != 0x7f ? 1 : 0;
  std::size_t n = 0;
  uint32_t cp = 0;
  if ((b0 & 0xe0) == 0xc0) n = 2, cp = b0 & 0x1f;
  else if ((b0 & 0xf0) == 0xe0) n = 3, cp = b0 & 0x0f;
  else if ((b0 & 0xf8) == 0xf0) n = 4, cp = b0 & 0x07;
  else return 0;
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3f);
  }
  constexpr uint32_t kMinOfLength[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMinOfLength[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;
  if (cp >= 0x80 && cp <= 0x9f) return 0;  // C1 controls
  return n;
}

std::string push_rejection(double speed, const CommandContext& c) {
  if (!std::isfinite(speed)) return fmt::format("push speed {} is not a finite number", speed);
  if (!c.has_plate) return "the scene has no pushed section (push.x_min == push.x_max)";
  if (std::abs(speed) > kMaxPushSpeed)
    return fmt::format("push speed {:g} is outside [-{:g}, {:g}] sqrt(g d)", speed, kMaxPushSpeed, kMaxPushSpeed);
  constexpr double eps = 1e-9;
  if (speed > 0 && c.plate_height >= c.plate_z_max - eps)
    return fmt::format("the plate is at its highest position ({:g} d = push.z_max): pushing up would drive it outside "
                       "[0, {:g}] d",
                       c.plate_height, c.plate_z_max);
  if (speed < 0 && c.plate_height <= eps)
    return fmt::format("the plate is at the base (0 d): moving down would drive it outside [0, {:g}] d",
                       c.plate_z_max);
  return "";
}

std::string orifice_rejection(double width, const CommandContext& c) {
  if (!std::isfinite(width) || width < 0)
    return fmt::format("orifice width {} must be a finite number >= 0 (0 keeps the current width)", width);
  if (width > 0 && (c.orifice_center - width / 2 < 0 || c.orifice_center + width / 2 > c.container_width))
    return fmt::format("orifice width {:g} d centred at {:g} d does not fit in the {:g} d base", width,
                       c.orifice_center, c.container_width);
  return "";
}

}  // namespace

std::string printable(const std::string& text, std::size_t max_bytes) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = printable_char_bytes(text, i);
    const std::string piece = n > 0 ? text.substr(i, n) : fmt::format("\\x{:02x}", static_cast<unsigned char>(text[i]));
    if (out.size() + piece.size() > max_bytes) return fmt::format("{}... ({} bytes)", out, text.size());
    out += piece;
    i += std::max<std::size_t>(n, 1);
  }
  return out;
}

std::string source_rejection(const std::string& source) {
  if (source.empty()) return "source is empty (a command names who sends it)";
  if (source.size() > kMaxSourceBytes)
    return fmt::format("source is {} bytes, longer than {} ('{}')", source.size(), kMaxSourceBytes,
                       printable(source, 64));
  for (std::size_t i = 0; i < source.size();) {
    const std::size_t n = printable_char_bytes(source, i);
    if (n == 0)
      return fmt::format("source '{}' is not printable UTF-8 (byte {} of {})", printable(source, 64), i,
                         source.size());
    i += n;
  }
  return "";
}

namespace {
/// The verdict of one rule: broken if it gave a reason.
Verdict broken(const char* rule, std::string reason) {
  return {reason.empty() ? "" : rule, std::move(reason)};
}
}  // namespace

Verdict judge_command(const granflow::BoundaryCommand& command, const CommandContext& context,
                      const SeqHistory& history) {
  if (command.unit() != context.unit)
    return {"unit", fmt::format("unit '{}' is not this daemon's unit '{}'", printable(command.unit(), 64), context.unit)};
  if (std::string why = source_rejection(command.source()); !why.empty()) return {"source", why};
  if (command.seq() == 0) return {"seq", "seq must be >= 1"};
  if (const uint64_t last = history.last(command.source()); command.seq() <= last)
    return {"seq", fmt::format("seq {} already seen from source '{}' (last seq {})", command.seq(), command.source(),
                               last)};
  const granflow::CommandKind kind = command.kind();
  switch (kind) {
    case granflow::ORIFICE_OPEN:
    case granflow::ORIFICE_CLOSE:
    case granflow::SET_PUSH_SPEED:
      if (context.failed)
        return {"model_failed", fmt::format("the model has failed: {} refused until reset", kind_name(kind))};
      if (kind == granflow::ORIFICE_OPEN) return broken("orifice_width", orifice_rejection(command.orifice_width(), context));
      if (kind == granflow::SET_PUSH_SPEED) return broken("push_speed", push_rejection(command.push_speed(), context));
      return {};
    case granflow::PAUSE:
    case granflow::RESUME:
    case granflow::RESET:
      return {};
  }
  return {"kind", fmt::format("unknown command kind {}", static_cast<long>(kind))};
}

std::string command_rejection(const granflow::BoundaryCommand& command, const CommandContext& context,
                              const SeqHistory& history) {
  return judge_command(command, context, history).reason;
}

}  // namespace granflow::dds
