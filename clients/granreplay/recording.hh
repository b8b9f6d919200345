// Recording: a session file as granreplay reads it (docs/session.md): layout
// version 1 (`granflow run --out`: scene, grid, frames) or 2 (a granflowd
// recording: also /frames/wall_time, /status, /state, /commands and root
// attrs unit, bead_diameter, writer; every v2 addition is optional). The
// frame series, the tables and the metadata are read at open; the fields of
// one frame at a time, straight into a FieldFrame (float32 as stored, so a
// replayed frame carries exactly the values the writer recorded).
//
// A missing file, a file that is not HDF5, a truncated one, one that is not
// a granflow session, or one whose datasets disagree is a DataError (exit 65)
// naming the file and what is wrong.
#pragma once

#include <cstdint>
#include <memory>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "granflow.h"

namespace granflow::granreplay {

/// One row of /status: a Status the daemon published (wall_time: s since the recording started).
struct RecordedStatus {
  double wall_time = 0, sim_time = 0;  ///< s, tau
  double real_time_factor = 0, tau_per_wall_second = 0, requested_pace = 0;
  uint64_t continuum_steps = 0, discrete_steps = 0, particles = 0, discharged = 0;
  double discharge_rate = 0;  ///< particles per tau
  uint64_t field_frames = 0, field_frames_skipped = 0;
  std::string health, health_message;
};

/// One row of /state: a BoundaryState the daemon published.
struct RecordedState {
  double wall_time = 0, sim_time = 0;  ///< s, tau
  bool orifice_open = false;
  double orifice_width = 0, push_speed = 0, plate_height = 0;  ///< d, sqrt(g d), d
  bool has_plate = false, paused = false;
  std::string last_accepted_source;
  uint64_t last_accepted_seq = 0;
  std::string last_rejected_source;
  uint64_t last_rejected_seq = 0;
  std::string last_rejected_reason;
};

/// One row of /commands: a BoundaryCommand the daemon received, with its fate.
struct RecordedCommand {
  double wall_time = 0, sim_time = 0;  ///< s, tau
  std::string source;
  uint64_t seq = 0;
  int32_t kind = 0;  ///< granflow::CommandKind value
  double push_speed = 0, orifice_width = 0;
  bool accepted = false;
  std::string reason;
};

/// The cell grid (/grid attrs).
struct RecordedGrid {
  uint32_t nx = 0, ny = 0, nz = 0;  ///< cells
  double h = 0, hy = 0;             ///< d
  std::array<double, 3> origin{0, 0, 0};  ///< d
  size_t cells() const { return size_t(nx) * ny * nz; }
};

class Recording {
 public:
  /// Opens `path` read-only (a file still being written in SWMR mode too) and
  /// reads everything but the fields. Throws DataError.
  explicit Recording(const std::string& path);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  const std::string& path() const { return path_; }
  int format_version() const { return format_version_; }
  /// Root attrs of v2 ("" / nullopt when absent, as in v1).
  const std::string& unit() const { return unit_; }
  const std::string& writer() const { return writer_; }
  std::optional<double> bead_diameter() const { return bead_diameter_; }  ///< m
  std::optional<int> part() const { return part_; }
  const std::string& previous() const { return previous_; }
  const std::string& scene_toml() const { return scene_toml_; }
  const RecordedGrid& grid() const { return grid_; }

  size_t frames() const { return time_.size(); }
  const std::vector<double>& time() const { return time_; }         ///< sim time per frame, tau
  const std::vector<int64_t>& step() const { return step_; }        ///< continuum steps per frame
  const std::vector<double>& wall_time() const { return wall_time_; }  ///< s per frame; empty without /frames/wall_time
  const std::vector<int64_t>& discharged() const { return discharged_; }      ///< empty unless coupled
  const std::vector<int64_t>& particles_in() const { return particles_in_; }  ///< empty unless coupled
  const std::vector<RecordedStatus>& status() const { return status_; }
  const std::vector<RecordedState>& state() const { return state_; }
  const std::vector<RecordedCommand>& commands() const { return commands_; }
  /// Whether the file has /commands (possibly empty), as opposed to none at all.
  bool has_command_table() const { return has_command_table_; }

  /// Fills `out` with frame `index` as the live daemon published it for
  /// `unit`: step, sim time, grid and the four float arrays. Throws DataError.
  void read_frame(size_t index, granflow::FieldFrame& out, const std::string& unit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int format_version_ = 0;
  std::string unit_, writer_, previous_, scene_toml_;
  std::optional<double> bead_diameter_;
  std::optional<int> part_;
  RecordedGrid grid_;
  std::vector<double> time_, wall_time_;
  std::vector<int64_t> step_, discharged_, particles_in_;
  std::vector<RecordedStatus> status_;
  std::vector<RecordedState> state_;
  std::vector<RecordedCommand> commands_;
  bool has_command_table_ = false;
};

}  // namespace granflow::granreplay
