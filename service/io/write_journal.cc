#include "io/write_journal.hh"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow::write_journal {

namespace {

/// The journal file, opened on first use: its path ("" = off) and descriptor.
struct Journal {
  std::string path;
  int fd = -1;
  int open_errno = 0;

  Journal() {
    const char* env = std::getenv(kEnvironmentVariable);
    if (!env || !*env) return;
    path = env;
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) open_errno = errno;
  }
};

const Journal& journal() {
  static const Journal j;  // thread-safe initialisation: the recorder's thread and the loop may both ask
  return j;
}

void append(std::string_view event, std::string_view kind, long n, const std::string& path) {
  const Journal& j = journal();
  if (j.path.empty()) return;
  if (j.fd < 0)
    throw OutputError(fmt::format("{}={}: cannot open the write journal: {}", kEnvironmentVariable, j.path,
                                  std::strerror(j.open_errno)));
  const std::string line = fmt::format("{} {} {} {}\n", event, kind, n, path);
  // One write(2) per line: O_APPEND keeps lines of concurrent writers whole.
  if (::write(j.fd, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
    throw OutputError(fmt::format("{}: cannot write the write journal: {}", j.path, std::strerror(errno)));
}

}  // namespace

bool enabled() { return !journal().path.empty(); }

void begin(std::string_view kind, long n, const std::string& path) { append("begin", kind, n, path); }

void end(std::string_view kind, long n, const std::string& path) { append("end", kind, n, path); }

}  // namespace granflow::write_journal
