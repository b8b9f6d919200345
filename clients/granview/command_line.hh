// granview's command line (CLI11): options into GranviewOptions, then the
// checks CLI11 cannot make (unit names, domain, --listen, rates).
#pragma once

#include <CLI/CLI.hpp>

#include "granview/granview_options.hh"

namespace granflow::granview {

/// Declares granview's options on `app`, writing into `options`.
void add_command_line(CLI::App& app, GranviewOptions& options, std::string& listen);

/// After parsing: splits `listen` ("host:port") and checks everything.
/// Throws UsageError with the reason.
void finish_options(GranviewOptions& options, const std::string& listen);

}  // namespace granflow::granview
