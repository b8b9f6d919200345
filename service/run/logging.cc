#include "run/logging.hh"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace granflow {

const std::vector<std::string>& log_subsystems() {
  static const std::vector<std::string> names{"cli", "io", "model", "daemon", "dds"};
  return names;
}

const std::vector<std::string>& log_level_names() {
  static const std::vector<std::string> names{"trace", "debug", "info", "warn", "error", "critical", "off"};
  return names;
}

void setup_logging(const std::string& level) {
  static auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink->set_pattern("[%H:%M:%S.%e] [%n] %^%l%$: %v");
  const auto lvl = spdlog::level::from_str(level);
  for (const std::string& name : log_subsystems()) {
    auto log = spdlog::get(name);
    if (!log) {
      log = std::make_shared<spdlog::logger>(name, sink);
      spdlog::register_logger(log);
    }
    log->set_level(lvl);
  }
}

std::shared_ptr<spdlog::logger> logger(const std::string& subsystem) {
  auto log = spdlog::get(subsystem);
  if (!log) {
    setup_logging("info");
    log = spdlog::get(subsystem);
  }
  return log;
}

}  // namespace granflow
