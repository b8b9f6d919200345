#include "cli/progress.hh"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "run/logging.hh"

namespace granflow {

namespace {

constexpr double kBarInterval = 0.1;  // wall seconds between bar redraws

/// Sim tau per wall second so far (0 if no wall time has passed).
double rate(double sim_time, double wall_seconds) { return wall_seconds > 0 ? sim_time / wall_seconds : 0.0; }

/// Wall seconds to reach `duration` at the rate so far (NaN if unknown).
double eta(double sim_time, double duration, double wall_seconds) {
  const double r = rate(sim_time, wall_seconds);
  return r > 0 ? std::max(0.0, duration - sim_time) / r : NAN;
}

}  // namespace

std::string format_clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

std::string format_progress_bar(double sim_time, double duration, double wall_seconds, int width) {
  const double frac = duration > 0 ? std::clamp(sim_time / duration, 0.0, 1.0) : 1.0;
  const int full = static_cast<int>(std::lround(frac * width));
  return fmt::format("[{}{}] {:.2f} / {:g} tau  {:.3g} tau/s  ETA {}", std::string(full, '#'),
                     std::string(width - full, '.'), sim_time, duration, rate(sim_time, wall_seconds),
                     format_clock(eta(sim_time, duration, wall_seconds)));
}

std::string format_progress_line(double sim_time, double duration, double wall_seconds) {
  const double pct = duration > 0 ? std::clamp(100 * sim_time / duration, 0.0, 100.0) : 100.0;
  return fmt::format("t = {:.4g} / {:g} tau ({:.0f}%), {:.3g} tau/s, ETA {}", sim_time, duration, pct,
                     rate(sim_time, wall_seconds), format_clock(eta(sim_time, duration, wall_seconds)));
}

Progress::Mode Progress::mode_for_stderr(bool quiet) {
  if (quiet) return Mode::Quiet;
  return isatty(STDERR_FILENO) ? Mode::Bar : Mode::Lines;
}

Progress::Progress(Mode mode, double duration, std::FILE* out, double line_interval)
    : mode_(mode), duration_(duration), out_(out), line_interval_(line_interval) {}

Progress::~Progress() {
  if (line_open_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

void Progress::update(double sim_time, double wall_seconds, const std::string& detail) {
  const double interval = mode_ == Mode::Bar ? kBarInterval : line_interval_;
  if (mode_ != Mode::Quiet && wall_seconds - last_draw_ >= interval) draw(sim_time, wall_seconds, detail);
}

void Progress::finish(double sim_time, double wall_seconds, const std::string& detail) {
  if (mode_ == Mode::Quiet) return;
  draw(sim_time, wall_seconds, detail);
  if (line_open_) {
    std::fputc('\n', out_);
    std::fflush(out_);
    line_open_ = false;
  }
}

void Progress::draw(double sim_time, double wall_seconds, const std::string& detail) {
  last_draw_ = wall_seconds;
  const std::string tail = detail.empty() ? "" : "  " + detail;
  if (mode_ == Mode::Bar) {
    // \r back to the line start, ESC[K clears what the previous bar left.
    std::fprintf(out_, "\r%s%s\x1b[K", format_progress_bar(sim_time, duration_, wall_seconds).c_str(), tail.c_str());
    std::fflush(out_);
    line_open_ = true;
  } else if (mode_ == Mode::Lines) {
    logger("cli")->info("progress: {}{}", format_progress_line(sim_time, duration_, wall_seconds),
                        detail.empty() ? "" : ", " + detail);
  }
}

}  // namespace granflow
