// Error types of granflow. Setup errors are thrown and caught once in main,
// which maps them to sysexits codes (see exit_code()).
#pragma once

#include <stdexcept>
#include <string>

namespace granflow {

/// Bad command line (sysexits EX_USAGE = 64).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Malformed input data file, e.g. a packing (EX_DATAERR = 65).
struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Invalid scene or configuration (EX_CONFIG = 78).
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The solution became non-finite or unstable; says step, time and cell.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An I/O failure writing output (EX_IOERR = 74).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// sysexits code for an exception caught in main; 70 (EX_SOFTWARE) for the rest.
inline int exit_code(const std::exception& e) {
  if (dynamic_cast<const UsageError*>(&e)) return 64;
  if (dynamic_cast<const DataError*>(&e)) return 65;
  if (dynamic_cast<const ConfigError*>(&e)) return 78;
  if (dynamic_cast<const OutputError*>(&e)) return 74;
  if (dynamic_cast<const NumericalError*>(&e)) return 70;
  return 70;
}

}  // namespace granflow
