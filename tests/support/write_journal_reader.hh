// What a granflow process's write journal (service/io/write_journal.hh,
// GRANFLOW_WRITE_JOURNAL) says after the process was killed: per kind of
// write (frame, snapshot, checkpoint) the last one begun and the last one
// reported on disk, and whether a write was in progress at the kill.
// Parsed here independently of the writer (the test reads the lines).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace granflow::test {

/// One journal line: "begin|end KIND N PATH".
struct JournalLine {
  bool begin = false;
  std::string kind;  ///< frame, snapshot, checkpoint
  long number = 0;
  std::string path;
};

struct WriteJournal {
  std::vector<JournalLine> lines;
  /// The last line of `kind` (nullptr if none).
  const JournalLine* last(const std::string& kind) const;
  /// The highest number of `kind` with an "end" line (0 if none): reported on disk.
  long ended(const std::string& kind) const;
  /// The highest number of `kind` with a "begin" line (0 if none).
  long begun(const std::string& kind) const;
  /// Whether the last line of `kind` is a "begin": that write was in progress.
  bool in_progress(const std::string& kind) const;
};

/// Reads the journal at `path` (empty if the file is absent). A line that
/// does not parse is an error (std::runtime_error): the writer wrote it whole.
WriteJournal read_write_journal(const std::string& path);

/// Waits up to `seconds` until the journal at `path` (which may not exist
/// yet) has a "begin" (`begin` true) or "end" line of `kind` numbered `n` or
/// more, and returns it; nullopt on timeout. Woken by inotify on the
/// journal's directory, so the caller learns of the line within a scheduler
/// wake-up of the writer's write(2) (a kill test aims a SIGKILL with it).
std::optional<JournalLine> wait_for_journal(const std::string& path, bool begin, const std::string& kind, long n,
                                            double seconds);

}  // namespace granflow::test
