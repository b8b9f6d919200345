// How granctl prints its results: a few aligned lines for a person, or one
// JSON object (--json) for a script. Keys of the JSON objects: docs/granctl.md.
#pragma once

#include <string>

#include "granctl/command_client.hh"
#include "granctl/granctl_options.hh"
#include "granflow.h"

namespace granflow::granctl {

/// The exit code of a command's outcome: 0 accepted, 1 rejected, 69 no daemon / no answer.
int exit_code(CommandResult result);
template <class Command, class Ack>
int exit_code(const Outcome<Command, Ack>& outcome) {
  return exit_code(outcome.result);
}

/// "accepted", "rejected", "no_daemon" or "no_answer".
std::string result_name(CommandResult result);

/// The command line that would send `command` again, e.g. "push --speed 0.05".
std::string describe(const granflow::BoundaryCommand& command);

/// The command line that would send a replay command again, e.g. "replay seek 12.5".
std::string describe(const granflow::ReplayCommand& command);

std::string outcome_text(const CommandOutcome& outcome);
std::string outcome_json(const CommandOutcome& outcome);
std::string outcome_text(const ReplayOutcome& outcome);
std::string outcome_json(const ReplayOutcome& outcome);

std::string state_text(const granflow::BoundaryState& state);
std::string state_json(const granflow::BoundaryState& state);

std::string status_text(const granflow::Status& status);
std::string status_json(const granflow::Status& status);

/// {"result": "no_daemon", "unit": ..., "error": message}: what --json prints
/// for state/status/watch when exit code 69.
std::string unavailable_json(const std::string& unit, const std::string& result, const std::string& message);

}  // namespace granflow::granctl
