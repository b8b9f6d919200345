#include "granreplay/playlist.hh"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow::granreplay {

namespace {

constexpr size_t kNone = std::numeric_limits<size_t>::max();

/// Sim times within this of a bound count as on it (frame times are the
/// solver's, which pass a nominal time by rounding).
constexpr double kTimeSlack = 1e-9;

/// The newest row of `rows` (by wall_time, rows in recorded order) with wall_time <= `at`.
template <class Row>
std::optional<size_t> newest_at_or_before(const std::vector<Row>& rows, double at) {
  std::optional<size_t> found;
  for (size_t i = 0; i < rows.size() && rows[i].wall_time <= at; ++i) found = i;
  return found;
}

}  // namespace

Playlist::Playlist(const Recording& r, const PlaylistOptions& o) {
  const size_t n = r.frames();
  if (n == 0) throw DataError(fmt::format("{}: the recording has no frames", r.path()));
  frame_at_.resize(n);
  const bool wall = r.wall_time().size() >= n;
  for (size_t i = 0; i < n; ++i) {
    double at = wall ? r.wall_time()[i] : (r.time()[i] - r.time()[0]) * o.seconds_per_tau;
    if (!std::isfinite(at)) at = i ? frame_at_[i - 1] : 0.0;
    frame_at_[i] = i ? std::max(frame_at_[i - 1], at) : at;
  }

  // The frames played: from the first at start_offset to the last at or before end.
  const double t0 = r.time()[0];
  first_frame_ = kNone;
  for (size_t i = 0; i < n && first_frame_ == kNone; ++i)
    if (r.time()[i] - t0 >= o.start_offset - kTimeSlack) first_frame_ = i;
  if (first_frame_ == kNone)
    throw UsageError(fmt::format("--start-offset {:g}: after the last frame ({:g} tau after the first)",
                                 o.start_offset, r.time()[n - 1] - t0));
  last_frame_ = first_frame_;
  for (size_t i = first_frame_; i < n; ++i) {
    if (o.end && r.time()[i] - t0 > *o.end + kTimeSlack) break;
    last_frame_ = i;
  }
  if (o.end && r.time()[first_frame_] - t0 > *o.end + kTimeSlack)
    throw UsageError(fmt::format("--end {:g}: before the first frame played ({:g} tau)", *o.end,
                                 r.time()[first_frame_] - t0));

  const double from = frame_at_[first_frame_], to = frame_at_[last_frame_];
  for (size_t i = first_frame_; i <= last_frame_; ++i) events_.push_back({ReplayEvent::Kind::frame, i, frame_at_[i]});
  const auto add_rows = [&](const auto& rows, ReplayEvent::Kind kind) {
    double previous = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      const double at = std::max(previous, std::isfinite(rows[i].wall_time) ? rows[i].wall_time : previous);
      previous = at;
      if (at > from && at <= to) events_.push_back({kind, i, at});
    }
    if (const auto before = newest_at_or_before(rows, from)) prelude_.push_back({kind, *before, rows[*before].wall_time});
  };
  add_rows(r.state(), ReplayEvent::Kind::state);
  add_rows(r.status(), ReplayEvent::Kind::status);
  // Recorded order; at the same instant the state and status before the frame
  // (the daemon publishes a frame after the commands that led to it).
  std::stable_sort(events_.begin(), events_.end(), [](const ReplayEvent& a, const ReplayEvent& b) {
    if (a.at != b.at) return a.at < b.at;
    return static_cast<int>(a.kind) < static_cast<int>(b.kind);
  });
  frame_position_.assign(n, kNone);
  for (size_t p = 0; p < events_.size(); ++p)
    if (events_[p].kind == ReplayEvent::Kind::frame) frame_position_[events_[p].index] = p;
}

std::optional<size_t> Playlist::position_of_frame(size_t index) const {
  if (index >= frame_position_.size() || frame_position_[index] == kNone) return std::nullopt;
  return frame_position_[index];
}

std::optional<size_t> Playlist::frame_at_or_after(const Recording& r, double sim_time) const {
  for (size_t i = first_frame_; i <= last_frame_; ++i)
    if (r.time()[i] >= sim_time - kTimeSlack) return i;
  return std::nullopt;
}

std::vector<ReplayEvent> Playlist::context_at(size_t position) const {
  std::optional<ReplayEvent> state, status;
  for (const ReplayEvent& e : prelude_) (e.kind == ReplayEvent::Kind::state ? state : status) = e;
  for (size_t p = 0; p <= position && p < events_.size(); ++p) {
    if (events_[p].kind == ReplayEvent::Kind::state) state = events_[p];
    if (events_[p].kind == ReplayEvent::Kind::status) status = events_[p];
  }
  std::vector<ReplayEvent> out;
  if (state) out.push_back(*state);
  if (status) out.push_back(*status);
  return out;
}

}  // namespace granflow::granreplay
