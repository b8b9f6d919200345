#include "granview/command_line.hh"

#include <arpa/inet.h>
#include <fmt/format.h>

#include <cmath>

#include "dds/topic_names.hh"
#include "model/errors.hh"

namespace granflow::granview {

void add_command_line(CLI::App& app, GranviewOptions& o, std::string& listen) {
  app.add_option("--domain", o.domain, "DDS domain id (0..232)")->capture_default_str();
  app.add_option("--units", o.units, "units (silo names) to show, comma separated: topics rt/granflow/UNIT/...")
      ->delimiter(',');
  app.add_flag("--all", o.all, "also show every unit discovered on the domain (from its status topic)");
  app.add_option("--listen", listen,
                 "HOST:PORT the page is served on; loopback by default, any other address only when given here "
                 "(port 0: any free port, printed at startup)")
      ->capture_default_str();
  app.add_flag("--read-only", o.read_only, "no operator controls in the page; command requests are refused (403)");
  app.add_option("--dds-config", o.dds_config,
                 "TOML file with a [dds] table naming the network (docs/dds.md); default: this machine only")
      ->check(CLI::ExistingFile);
  app.add_option("--max-fps", o.max_fps, "frames per second sent to each browser at most (latest frame only)")
      ->capture_default_str();
  app.add_option("--command-timeout", o.command_timeout, "seconds to wait for a daemon's acknowledgement")
      ->capture_default_str();
  app.add_option("--max-streams", o.max_streams, "browsers streaming at once (more are refused with 503)")
      ->capture_default_str();
}

void finish_options(GranviewOptions& o, const std::string& listen) {
  try {
    dds::validate_domain_id(o.domain);
    for (const auto& unit : o.units) dds::validate_unit_name(unit);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (o.units.empty() && !o.all) throw UsageError("no units: give --units a,b or --all");

  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size())
    throw UsageError(fmt::format("--listen '{}': expected HOST:PORT, e.g. 127.0.0.1:8080", listen));
  o.listen_host = listen.substr(0, colon);
  if (o.listen_host == "localhost") o.listen_host = "127.0.0.1";
  in_addr address{};
  if (inet_pton(AF_INET, o.listen_host.c_str(), &address) != 1)
    throw UsageError(fmt::format("--listen '{}': host must be an IPv4 address (e.g. 127.0.0.1)", listen));
  const std::string port = listen.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoi(port) > 65535)
    throw UsageError(fmt::format("--listen '{}': port must be 0..65535", listen));
  o.listen_port = std::stoi(port);

  if (!(std::isfinite(o.max_fps) && o.max_fps > 0 && o.max_fps <= 60))
    throw UsageError(fmt::format("--max-fps {}: must be in (0, 60]", o.max_fps));
  if (!(std::isfinite(o.command_timeout) && o.command_timeout > 0 && o.command_timeout <= 600))
    throw UsageError(fmt::format("--command-timeout {}: must be a number of seconds in (0, 600]", o.command_timeout));
  if (o.max_streams < 1 || o.max_streams > 256)
    throw UsageError(fmt::format("--max-streams {}: must be 1..256", o.max_streams));
}

}  // namespace granflow::granview
