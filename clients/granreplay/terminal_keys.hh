// TerminalKeys: single key presses from stdin while it is a terminal
// (non-canonical mode without echo, restored by the destructor), so an
// operator can pause (space), step (s) and quit (q) a replay. Not a
// terminal: no keys, stdin is left alone.
#pragma once

#include <optional>

#include <termios.h>

namespace granflow::granreplay {

class TerminalKeys {
 public:
  /// Takes over stdin when `enable` and stdin is a terminal.
  explicit TerminalKeys(bool enable);
  ~TerminalKeys();
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;

  bool active() const { return active_; }
  /// The next key pressed, if any (never blocks).
  std::optional<char> poll();

 private:
  bool active_ = false;
  termios saved_{};
};

}  // namespace granflow::granreplay
