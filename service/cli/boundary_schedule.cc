#include "cli/boundary_schedule.hh"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "run/logging.hh"
#include "run/run_model.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

double tolerance(double t) { return 1e-12 * std::max(1.0, std::abs(t)); }

}  // namespace

BoundarySchedule BoundarySchedule::read(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", path, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  BoundarySchedule schedule;
  std::vector<std::string> problems;
  for (const auto& [key, node] : root)
    if (key.str() != "command")
      problems.push_back(fmt::format("{}:{}: unknown table or key '{}' (expected [[command]] entries)", path,
                                     node.source().begin.line, key.str()));
  if (const toml::node* list = root.get("command")) {
    const toml::array* entries = list->as_array();
    if (!entries) problems.push_back(fmt::format("{}: 'command' must be an array of tables ([[command]])", path));
    for (size_t n = 0; entries && n < entries->size(); ++n) {
      const toml::table* entry = (*entries)[n].as_table();
      const long line = (*entries)[n].source().begin.line;
      const std::string where = fmt::format("{}:{}: command {}", path, line, n + 1);
      if (!entry) {
        problems.push_back(where + ": not a table");
        continue;
      }
      ScheduledCommand c;
      std::vector<std::string> parts;
      bool has_time = false;
      for (const auto& [k, v] : *entry) {
        const std::string key(k.str());
        // NaN when not a number: every check below then fails, as for a non-finite one.
        const double number = v.is_number() ? v.value_or(std::nan("")) : std::nan("");
        if (key == "t") {
          if (!std::isfinite(number) || number < 0) problems.push_back(where + ": t must be a number >= 0");
          else c.time = number, has_time = true;
        } else if (key == "orifice") {
          const std::optional<std::string> s = v.value<std::string>();
          if (!s || (*s != "open" && *s != "closed"))
            problems.push_back(where + ": orifice must be \"open\" or \"closed\"");
          else c.orifice_open = *s == "open", parts.push_back("orifice " + *s);
        } else if (key == "orifice_width") {
          if (!std::isfinite(number) || number <= 0) problems.push_back(where + ": orifice_width must be > 0");
          else c.orifice_width = number, parts.push_back(fmt::format("width {:g} d", number));
        } else if (key == "push_speed") {
          if (!std::isfinite(number)) problems.push_back(where + ": push_speed must be a finite number");
          else c.push_speed = number, parts.push_back(fmt::format("push speed {:g} d/tau", number));
        } else {
          problems.push_back(fmt::format("{}: unknown key '{}' (t, orifice, orifice_width, push_speed)", where, key));
        }
      }
      if (!has_time && std::none_of(problems.begin(), problems.end(), [&](const auto& p) { return p.starts_with(where); }))
        problems.push_back(where + ": no t");
      if (parts.empty()) problems.push_back(where + ": sets nothing (orifice, orifice_width or push_speed)");
      for (const std::string& p : parts) c.text += (c.text.empty() ? "" : ", ") + p;
      schedule.commands_.push_back(c);
    }
  }
  if (!problems.empty()) {
    std::string message;
    for (const std::string& p : problems) message += (message.empty() ? "" : "\n") + p;
    throw ConfigError(message);
  }
  std::stable_sort(schedule.commands_.begin(), schedule.commands_.end(),
                   [](const auto& a, const auto& b) { return a.time < b.time; });
  return schedule;
}

void BoundarySchedule::skip_before(double t) {
  while (next_ < commands_.size() && commands_[next_].time < t - tolerance(t)) ++next_;
}

void BoundarySchedule::apply_due(double t, RunModel& model) {
  while (next_ < commands_.size() && commands_[next_].time <= t + tolerance(t)) {
    const ScheduledCommand& c = commands_[next_++];
    if (c.orifice_width) model.set_orifice_width(*c.orifice_width);
    if (c.orifice_open) model.set_orifice_open(*c.orifice_open);
    if (c.push_speed) model.set_push_speed(*c.push_speed);
    logger("cli")->info("schedule: t = {:.6g} tau: {}", model.time(), c.text);
  }
}

}  // namespace granflow
