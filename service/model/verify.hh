// VERIFY(cond, message): checks an invariant of the program; on failure throws
// std::logic_error naming the file, line, condition and message. Not for user
// input (that is a ConfigError / DataError with a message for the user).
#pragma once

#include <stdexcept>
#include <string>

#define VERIFY(cond, msg)                                                          \
  do {                                                                             \
    if (!(cond))                                                                   \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                             ": invariant '" #cond "' failed: " + (msg));          \
  } while (0)
