// Progress: reports how far a run has got. On a terminal, a one-line bar redrawn
// in place (sim time / duration, tau per wall second, ETA); otherwise a plain log
// line every few wall seconds; nothing when quiet.
#pragma once

#include <cstdio>
#include <string>

namespace granflow {

class Progress {
 public:
  enum class Mode {
    Bar,    ///< redraw one line on a terminal
    Lines,  ///< a log line every line_interval wall seconds
    Quiet,  ///< nothing
  };

  /// Bar if stderr is a terminal, else Lines; Quiet if `quiet`.
  static Mode mode_for_stderr(bool quiet);

  /// `duration`: the sim time the run goes to, tau. Bar output goes to `out`.
  Progress(Mode mode, double duration, std::FILE* out = stderr, double line_interval = 5.0);
  /// Ends the bar line (so later messages start on a new line).
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// The run has reached `sim_time` (tau) after `wall_seconds` of stepping.
  /// Redraws at most every 0.1 s (bar) or line_interval s (lines). `detail`
  /// (e.g. "14000 in, 784 out") is appended to the output when not empty.
  void update(double sim_time, double wall_seconds, const std::string& detail = "");
  /// Final report at the end of a run (always drawn, bar then ends its line).
  void finish(double sim_time, double wall_seconds, const std::string& detail = "");

 private:
  void draw(double sim_time, double wall_seconds, const std::string& detail);

  Mode mode_;
  double duration_;
  std::FILE* out_;
  double line_interval_;
  double last_draw_ = -1e300;  ///< wall seconds of the last output
  bool line_open_ = false;     ///< a bar is on screen without its newline
};

/// "1:02:03", "2:03" or "0:05" for a number of seconds; "--:--" if unknown.
std::string format_clock(double seconds);

/// The bar text: "[#####.....]  3.20 / 10 tau  12.3 tau/s  ETA 0:05", `width` cells wide.
std::string format_progress_bar(double sim_time, double duration, double wall_seconds, int width = 30);

/// The plain line: "t = 3.2 / 10 tau (32%), 12.3 tau/s, ETA 0:05".
std::string format_progress_line(double sim_time, double duration, double wall_seconds);

}  // namespace granflow
