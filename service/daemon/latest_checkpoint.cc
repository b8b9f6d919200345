#include "daemon/latest_checkpoint.hh"

#include <algorithm>
#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "run/logging.hh"
#include "model/errors.hh"

namespace granflow {

namespace fs = std::filesystem;

std::optional<LatestCheckpoint> restore_latest(const std::string& dir, const std::vector<std::string>& overrides) {
  auto log = logger("io");
  std::vector<std::pair<fs::file_time_type, std::string>> candidates;  // newest first, below
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("checkpoint_", 0) != 0 || it->path().extension() != ".h5" || !it->is_regular_file()) continue;
    candidates.push_back({it->last_write_time(), it->path().string()});
  }
  if (ec && ec != std::errc::no_such_file_or_directory)
    log->warn("--restore-latest {}: cannot list the directory: {}", dir, ec.message());
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second > b.second;
  });
  std::vector<std::string> skipped;
  for (const auto& [when, path] : candidates) {
    try {
      RestoredRun run = restore_run(path, overrides);
      return LatestCheckpoint{path, std::move(run), std::move(skipped)};
    } catch (const DataError& e) {
      log->warn("--restore-latest: skipping {} (does not read completely): {}", path, e.what());
      skipped.push_back(fmt::format("{}: {}", path, e.what()));
    }
  }
  log->info("--restore-latest {}: no complete checkpoint ({} skipped): starting the scene at t = 0", dir,
            skipped.size());
  return std::nullopt;
}

}  // namespace granflow
