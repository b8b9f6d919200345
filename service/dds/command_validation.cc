#include "dds/command_validation.hh"

#include <cmath>

#include <fmt/format.h>

namespace granflow::dds {

uint64_t SeqHistory::last(const std::string& source) const {
  const auto it = last_.find(source);
  return it == last_.end() ? 0 : it->second;
}

void SeqHistory::record(const std::string& source, uint64_t seq) {
  uint64_t& last = last_[source];
  if (seq > last) last = seq;
}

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

std::string command_rejection(const granflow::BoundaryCommand& command, const CommandContext& context,
                              const SeqHistory& history) {
  if (command.unit() != context.unit)
    return fmt::format("unit '{}' is not this daemon's unit '{}'", command.unit(), context.unit);
  if (command.source().empty()) return "source is empty (a command names who sends it)";
  if (command.seq() == 0) return "seq must be >= 1";
  if (const uint64_t last = history.last(command.source()); command.seq() <= last)
    return fmt::format("seq {} already seen from source '{}' (last seq {})", command.seq(), command.source(), last);
  const granflow::CommandKind kind = command.kind();
  switch (kind) {
    case granflow::ORIFICE_OPEN:
    case granflow::ORIFICE_CLOSE:
    case granflow::SET_PUSH_SPEED:
      if (context.failed) return fmt::format("the model has failed: {} refused until reset", kind_name(kind));
      if (kind == granflow::ORIFICE_OPEN) return orifice_rejection(command.orifice_width(), context);
      if (kind == granflow::SET_PUSH_SPEED) return push_rejection(command.push_speed(), context);
      return "";
    case granflow::PAUSE:
    case granflow::RESUME:
    case granflow::RESET:
      return "";
  }
  return fmt::format("unknown command kind {}", static_cast<long>(kind));
}

}  // namespace granflow::dds
