// The granctl command line (CLI11): global options, one subcommand per
// action, each with --help. parse errors are CLI11's; semantic checks of
// the global options (unit name, domain, timeout) throw UsageError.
#pragma once

#include <CLI/CLI.hpp>

#include "granctl/granctl_options.hh"

namespace granflow::granctl {

/// Adds granctl's options and subcommands to `app`, storing into `options`.
/// After app.parse(), call finish_options().
void add_command_line(CLI::App& app, GranctlOptions& options);

/// Sets options.action from the parsed subcommand and checks the values
/// CLI11 cannot (unit name, domain range, timeout > 0, frames >= 1);
/// throws UsageError saying what is wrong.
void finish_options(const CLI::App& app, GranctlOptions& options);

}  // namespace granflow::granctl
