// Logging: one spdlog logger per subsystem ("cli", "io", "model", and
// granflowd's "daemon", "dds"), all writing to stderr through one sink
// (coloured on a terminal). The model library never
// logs; the CLI logs what the model reports on the "model" logger.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

namespace granflow {

/// The subsystems that have a logger.
const std::vector<std::string>& log_subsystems();

/// Level names accepted by --log-level (spdlog's: trace ... off).
const std::vector<std::string>& log_level_names();

/// Creates (or re-levels) the subsystem loggers at `level` (one of log_level_names()).
void setup_logging(const std::string& level);

/// The logger of `subsystem` (one of log_subsystems()); set up at "info" if
/// setup_logging() has not run.
std::shared_ptr<spdlog::logger> logger(const std::string& subsystem);

}  // namespace granflow
