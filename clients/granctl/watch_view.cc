#include "granctl/watch_view.hh"

#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "granctl/connection.hh"
#include "granctl/field_slice.hh"
#include "granctl/heat_map.hh"
#include "granctl/json_object.hh"
#include "granctl/report.hh"
#include "granflow.h"

namespace granflow::granctl {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::atomic<bool> stop_requested{false};

void request_stop(int) { stop_requested = true; }

struct TerminalSize {
  int columns = 100, lines = 40;
};

TerminalSize terminal_size() {
  TerminalSize size;
  winsize ws{};
  if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) {
    size.columns = ws.ws_col;
    size.lines = ws.ws_row;
    return size;
  }
  if (const char* c = std::getenv("COLUMNS")) size.columns = std::max(10, std::atoi(c));
  if (const char* l = std::getenv("LINES")) size.lines = std::max(8, std::atoi(l));
  return size;
}

/// Takes every unread sample of `reader`, keeping the newest valid one in `latest`.
template <class Sample>
bool take_latest(fdds::DataReader& reader, std::optional<Sample>& latest) {
  Sample sample;
  fdds::SampleInfo info;
  bool got = false;
  while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) {
      latest = sample;
      got = true;
    }
  return got;
}

std::string status_line(const granflow::FieldFrame& frame, const std::optional<granflow::Status>& status,
                        const std::optional<granflow::BoundaryState>& state, double seconds_since_frame) {
  std::string line = fmt::format("{}  t = {:.2f} tau  step {}", frame.unit(), frame.sim_time(), frame.step());
  if (status)
    line += fmt::format(" | {}  rtf {:.2f}  {} in  {} out ({:.3g}/tau)", status->health(), status->real_time_factor(),
                        status->particles(), status->discharged(), status->discharge_rate());
  if (state) {
    line += state->orifice_open() ? fmt::format(" | orifice open {:.3g} d", state->orifice_width()) : " | orifice closed";
    if (state->has_plate())
      line += fmt::format("  plate {:.3g} d at {:.3g}", state->plate_height(), state->push_speed());
    if (state->paused()) line += "  [paused]";
  }
  if (seconds_since_frame > 2) line += fmt::format("  (no frame for {:.0f} s)", seconds_since_frame);
  return line;
}

std::string frame_json(const granflow::FieldFrame& frame, const FieldSlice& slice, WatchField field,
                       const ColorScale& scale, const std::optional<granflow::Status>& status) {
  double low = INFINITY, high = -INFINITY, sum = 0;
  std::size_t n = 0;
  std::string rows = "[", solid = "[";
  for (std::size_t k = 0; k < slice.nz; ++k) {
    rows += k ? ", [" : "[";
    solid += k ? ", [" : "[";
    for (std::size_t i = 0; i < slice.nx; ++i) {
      const double v = slice.at(i, k);
      rows += (i ? ", " : "") + json_number(v);
      solid += (i ? ", " : "") + std::string(slice.is_solid(i, k) ? "1" : "0");
      if (std::isfinite(v)) {
        low = std::min(low, v);
        high = std::max(high, v);
        sum += v;
        ++n;
      }
    }
    rows += "]";
    solid += "]";
  }
  rows += "]";
  solid += "]";
  JsonObject j;
  j.add("unit", frame.unit())
      .add("step", static_cast<std::uint64_t>(frame.step()))
      .add("sim_time", frame.sim_time())
      .add("field", field_name(field))
      .add("nx", static_cast<std::uint64_t>(slice.nx))
      .add("nz", static_cast<std::uint64_t>(slice.nz))
      .add("h", slice.h)
      .add("origin_x", slice.origin_x)
      .add("origin_z", slice.origin_z)
      .add("scale_low", scale.low)
      .add("scale_high", scale.high)
      .add("min", n ? low : NAN)
      .add("max", n ? high : NAN)
      .add("mean", n ? sum / n : NAN);
  if (status) j.add("health", status->health()).add("discharged", static_cast<std::uint64_t>(status->discharged()));
  j.add_raw("slice", rows);
  j.add_raw("solid", solid);
  return j.str() + "\n";
}

std::string frame_text(const granflow::FieldFrame& frame, const FieldSlice& slice, WatchField field,
                       const ColorScale& scale, Colors colors, const std::optional<granflow::Status>& status,
                       const std::optional<granflow::BoundaryState>& state, double seconds_since_frame) {
  const TerminalSize size = terminal_size();
  std::string out = status_line(frame, status, state, seconds_since_frame) + "\n";
  out += render_heat_map(slice, scale, colors, size.columns, std::max(4, size.lines - 4));
  const char* unit = field == WatchField::phi ? "" : field == WatchField::speed ? " (sqrt(g d))" : " (m g/d^2)";
  out += render_legend(field_name(field) + unit, scale, colors);
  out += render_solid_key(slice, colors);
  return out;
}

/// Clears to the end of each line, so a redraw over a longer one leaves nothing behind.
std::string with_line_clears(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') out += "\x1b[K";
    out += c;
  }
  return out;
}

void write_out(const std::string& s) {
  std::fwrite(s.data(), 1, s.size(), stdout);
  std::fflush(stdout);
}

}  // namespace

int watch(dds::Participant& participant, const GranctlOptions& options) {
  fdds::DataReader* fields = participant.create_reader(options.unit, dds::TopicKind::fields);
  fdds::DataReader* statuses = participant.create_reader(options.unit, dds::TopicKind::status);
  fdds::DataReader* states = participant.create_reader(options.unit, dds::TopicKind::state);

  const bool live = isatty(STDOUT_FILENO) && !options.frames && !options.json;
  const long frames_wanted = live ? -1 : options.frames.value_or(1);
  const Colors colors = resolve_colors(options.colors);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  const Deadline first_frame(options.timeout);
  std::optional<granflow::FieldFrame> frame;
  std::optional<granflow::Status> status;
  std::optional<granflow::BoundaryState> state;
  long printed = 0;
  auto last_frame_at = std::chrono::steady_clock::now();
  if (live) write_out("\x1b[?25l\x1b[2J");  // hide the cursor, clear the screen

  while (!stop_requested && (frames_wanted < 0 || printed < frames_wanted)) {
    if (!frame && first_frame.expired()) break;
    fields->wait_for_unread_message(eprosima::fastrtps::Duration_t(0.2L));
    take_latest(*statuses, status);
    take_latest(*states, state);
    const bool fresh = take_latest(*fields, frame);
    if (fresh) last_frame_at = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame_at).count();
    if (!frame || (!fresh && !(live && since > 2))) continue;  // live: keep saying how long the silence is

    const FieldSlice slice = slice_of(*frame, options.field);
    const ColorScale scale = scale_for(slice, options.field);
    if (options.json) {
      write_out(frame_json(*frame, slice, options.field, scale, status));
    } else if (live) {  // cursor home, redraw over the last frame, clear what is below
      const std::string text = frame_text(*frame, slice, options.field, scale, colors, status, state, since);
      write_out(fmt::format("\x1b[H{}\x1b[J", with_line_clears(text)));
    } else {
      if (printed) write_out("\n");
      write_out(frame_text(*frame, slice, options.field, scale, colors, status, state, 0));
    }
    if (fresh) ++printed;
  }
  if (live) write_out("\x1b[?25h");  // the cursor back

  if (!frame && !stop_requested) {
    fdds::SubscriptionMatchedStatus matched{};
    fields->get_subscription_matched_status(matched);
    const std::string message =
        matched.current_count > 0
            ? fmt::format("the daemon of unit '{}' published no FieldFrame within the timeout", options.unit)
            : fmt::format("no daemon of unit '{}' on domain {} publishes fields (no writer on {} within the timeout)",
                          options.unit, options.domain, dds::topic_name(options.unit, dds::TopicKind::fields));
    if (options.json) write_out(unavailable_json(options.unit, matched.current_count > 0 ? "no_answer" : "no_daemon", message));
    std::fprintf(stderr, "granctl: %s\n", message.c_str());
    return 69;
  }
  return 0;
}

}  // namespace granflow::granctl
