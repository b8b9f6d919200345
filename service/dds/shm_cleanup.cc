#include "dds/shm_cleanup.hh"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <system_error>
#include <vector>

namespace granflow::dds {

namespace {

namespace fs = std::filesystem;

/// fastrtps_ followed by exactly 16 lowercase letters or digits (a segment id).
bool is_segment_name(const std::string& base) {
  const std::string prefix = "fastrtps_";
  if (!base.starts_with(prefix) || base.size() != prefix.size() + 16) return false;
  for (size_t i = prefix.size(); i < base.size(); ++i)
    if (!(std::isdigit(static_cast<unsigned char>(base[i])) || std::islower(static_cast<unsigned char>(base[i]))))
      return false;
  return true;
}

/// Whether some process holds a flock() on `path` (it cannot be locked exclusively now).
bool is_held(const fs::path& path) {
  const int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0) return true;  // cannot tell: leave it alone
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!held) flock(fd, LOCK_UN);
  close(fd);
  return held;
}

bool old_enough(const fs::path& path, double min_age_seconds) {
  std::error_code ec;
  const auto written = fs::last_write_time(path, ec);
  if (ec) return false;
  const auto age = fs::file_time_type::clock::now() - written;
  return std::chrono::duration<double>(age).count() >= min_age_seconds;
}

}  // namespace

ShmCleanup clean_stale_shared_memory(const std::string& dir, double min_age_seconds) {
  ShmCleanup result;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return result;
  std::vector<fs::path> locks;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= 3) continue;
    const std::string base = name.substr(0, name.size() - 3);
    if (name.ends_with("_el") && is_segment_name(base)) locks.push_back(entry.path());
  }
  for (const fs::path& lock : locks) {
    const std::string name = lock.filename().string();
    const std::string base = name.substr(0, name.size() - 3);
    if (!old_enough(lock, min_age_seconds) || is_held(lock)) {
      ++result.in_use;
      continue;
    }
    fs::remove(lock.parent_path() / base, ec);
    fs::remove(lock, ec);
    ++result.segments;
  }
  return result;
}

}  // namespace granflow::dds
