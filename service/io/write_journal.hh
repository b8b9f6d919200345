// WriteJournal: an opt-in trace of the durable writes a granflow process
// makes, for the kill tests (docs/session.md, docs/checkpoint.md, "Kill
// tests"). Off unless the environment variable GRANFLOW_WRITE_JOURNAL names
// a file; then every session frame, particle snapshot and checkpoint write
// appends one line before it starts and one once it is on disk:
//
//   begin frame 17 /tmp/run.h5        (the 17th frame of that file)
//   end frame 17 /tmp/run.h5          (written and flushed)
//   begin checkpoint 3 ckpt/checkpoint_step000000042_t0.4100.h5
//   end checkpoint 3 ckpt/...h5       (fsynced and renamed to that name)
//
// Each line is one write(2) to a file opened with O_APPEND, made before the
// next HDF5 call, so it is in the kernel when a SIGKILL lands: after a kill
// the journal says what was reported complete ("end") and whether a write
// was in progress (a "begin" without its "end"). The counter is the 1-based
// number of the frame (snapshot) in its file, or of the checkpoint in this
// process; the path is the file's final name.
#pragma once

#include <string>
#include <string_view>

namespace granflow::write_journal {

inline constexpr const char* kEnvironmentVariable = "GRANFLOW_WRITE_JOURNAL";

/// Whether GRANFLOW_WRITE_JOURNAL is set (read once per process).
bool enabled();

/// "begin KIND N PATH": the write of `kind` number `n` to `path` starts.
/// Does nothing when the journal is off. Throws OutputError if the journal
/// file cannot be opened or written.
void begin(std::string_view kind, long n, const std::string& path);

/// "end KIND N PATH": that write is on disk. Same rules as begin().
void end(std::string_view kind, long n, const std::string& path);

}  // namespace granflow::write_journal
