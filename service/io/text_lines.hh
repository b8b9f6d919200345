// TextLines: a line-numbering reader for the project's whitespace-separated
// text formats (packing files, DEM reference fields), whose failures are
// DataError "source:line: message" (exit 65), and split_words, the word
// splitter they share.
#pragma once

#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace granflow {

/// Whitespace-separated words of a line (no comment handling).
std::vector<std::string_view> split_words(std::string_view line);

class TextLines {
 public:
  TextLines(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  /// Next raw line (a trailing '\r' removed); false at the end.
  bool next(std::string& line);
  /// Next line with words, its '#' comment cut, blank lines skipped; the
  /// words view an internal buffer valid until the next call. False at the end.
  bool next_words(std::vector<std::string_view>& words);

  long line() const { return line_; }  ///< 1-based number of the last line read
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const std::string& message) const { fail_at(line_, message); }
  [[noreturn]] void fail_at(long line, const std::string& message) const;

  /// A finite number (a leading '+' allowed); with allow_nan also nan, NaN or -nan.
  double number(std::string_view word, std::string_view what, bool allow_nan = false) const;
  /// An integer.
  long long integer(std::string_view word, std::string_view what) const;
  /// A non-negative int.
  int index(std::string_view word, std::string_view what) const;

 private:
  std::istream& in_;
  std::string source_;
  std::string text_;  ///< the line next_words() split
  long line_ = 0;
};

}  // namespace granflow
