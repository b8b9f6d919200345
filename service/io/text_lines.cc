#include "io/text_lines.hh"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow {

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool TextLines::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool TextLines::next_words(std::vector<std::string_view>& words) {
  while (next(text_)) {
    std::string_view text(text_);
    if (const size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    words = split_words(text);
    if (!words.empty()) return true;
  }
  return false;
}

void TextLines::fail_at(long line, const std::string& message) const {
  throw DataError(fmt::format("{}:{}: {}", source_, line, message));
}

double TextLines::number(std::string_view word, std::string_view what, bool allow_nan) const {
  if (allow_nan && (word == "nan" || word == "NaN" || word == "-nan")) return std::numeric_limits<double>::quiet_NaN();
  const char* begin = word.data();
  const char* end = word.data() + word.size();
  if (begin != end && *begin == '+') ++begin;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v))
    fail(fmt::format("{}: '{}' is not a {}number", what, word, allow_nan ? "" : "finite "));
  return v;
}

long long TextLines::integer(std::string_view word, std::string_view what) const {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || ptr != word.data() + word.size()) fail(fmt::format("{}: '{}' is not an integer", what, word));
  return v;
}

int TextLines::index(std::string_view word, std::string_view what) const {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || ptr != word.data() + word.size() || v < 0)
    fail(fmt::format("{}: '{}' is not a non-negative integer", what, word));
  return v;
}

}  // namespace granflow
