#include "support/write_journal_reader.hh"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace granflow::test {

const JournalLine* WriteJournal::last(const std::string& kind) const {
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (it->kind == kind) return &*it;
  return nullptr;
}

long WriteJournal::ended(const std::string& kind) const {
  long n = 0;
  for (const JournalLine& l : lines)
    if (!l.begin && l.kind == kind) n = std::max(n, l.number);
  return n;
}

long WriteJournal::begun(const std::string& kind) const {
  long n = 0;
  for (const JournalLine& l : lines)
    if (l.begin && l.kind == kind) n = std::max(n, l.number);
  return n;
}

bool WriteJournal::in_progress(const std::string& kind) const {
  const JournalLine* l = last(kind);
  return l && l->begin;
}

WriteJournal read_write_journal(const std::string& path) {
  WriteJournal j;
  std::ifstream in(path, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Whole lines only: a kill inside the journal's own write(2) could leave a
  // piece of one without its newline (read as not written: conservative).
  size_t start = 0;
  for (size_t nl = all.find('\n'); nl != std::string::npos; start = nl + 1, nl = all.find('\n', start)) {
    const std::string text = all.substr(start, nl - start);
    std::istringstream words(text);
    JournalLine l;
    std::string event;
    if (!(words >> event >> l.kind >> l.number) || (event != "begin" && event != "end"))
      throw std::runtime_error(path + ": not a journal line: " + text);
    l.begin = event == "begin";
    std::getline(words >> std::ws, l.path);
    if (l.path.empty()) throw std::runtime_error(path + ": no path in: " + text);
    j.lines.push_back(l);
  }
  return j;
}

std::optional<JournalLine> wait_for_journal(const std::string& path, bool begin, const std::string& kind, long n,
                                            double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  const int fd = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  if (fd < 0) throw std::runtime_error("inotify_init1 failed");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (inotify_add_watch(fd, dir.empty() ? "." : dir.c_str(), IN_MODIFY | IN_CREATE) < 0) {
    ::close(fd);
    throw std::runtime_error("cannot watch " + dir);
  }
  std::optional<JournalLine> found;
  for (;;) {
    // Looked at after the watch is in place: no line can slip between.
    for (const JournalLine& l : read_write_journal(path).lines)
      if (l.begin == begin && l.kind == kind && l.number >= n) {
        found = l;
        break;
      }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (found || left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(std::min<long>(left.count(), 100)));
    char events[4096];
    while (::read(fd, events, sizeof events) > 0) {
    }
  }
  ::close(fd);
  return found;
}

}  // namespace granflow::test
