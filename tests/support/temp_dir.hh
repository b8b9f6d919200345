// TempDir: a fresh directory under $TMPDIR (or /tmp) for one test, removed with
// everything in it when the TempDir goes away.
#pragma once

#include <string>
#include <vector>

namespace granflow::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  /// path()/name
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  /// Writes `text` to path()/name and returns that path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::string path_;
};

/// The whole content of a file ("" if it cannot be read).
std::string read_text(const std::string& path);

/// The paths in `dir` whose names hold ".tmp-": a file being written under its
/// temporary name (sidecars, checkpoints), or one left behind.
std::vector<std::string> temporary_files(const std::string& dir);

}  // namespace granflow::test
