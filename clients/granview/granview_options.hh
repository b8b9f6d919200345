// GranviewOptions: one granview invocation as parsed from its command line:
// which DDS domain and units to show, where to serve the page, whether the
// page may command, and how often frames go to each browser.
#pragma once

#include <string>
#include <vector>

namespace granflow::granview {

struct GranviewOptions {
  int domain = 0;                  ///< DDS domain id, 0..232
  std::vector<std::string> units;  ///< --units: shown from the start (a unit without a daemon shows "no data")
  bool all = false;                ///< --all: also every unit discovered on the domain (rt/granflow/<unit>/status)
  std::string listen_host = "127.0.0.1";  ///< address the HTTP server binds (loopback unless --listen says otherwise)
  int listen_port = 8080;                 ///< TCP port; 0 = any free port (printed at startup)
  bool read_only = false;          ///< no controls in the page; command requests get 403
  std::string dds_config;          ///< TOML file with a [dds] table (docs/dds.md); "" = loopback defaults
  double max_fps = 5;              ///< frames per second sent to each browser at most (latest frame only)
  double command_timeout = 5;      ///< s: longest wait for a daemon's match and ack per command
  int max_streams = 16;            ///< browsers streaming at once; more get 503
};

}  // namespace granflow::granview
