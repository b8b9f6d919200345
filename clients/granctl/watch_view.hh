// watch: granctl's live view of a unit. A status line (from Status and
// BoundaryState when the daemon publishes them) and a heat map of the
// y-averaged x-z slice of one field, redrawn for each FieldFrame. Only a
// reader: keep-last-1 readers, so a slow terminal costs frames here and
// nothing in the daemon.
#pragma once

#include "dds/participant.hh"
#include "granctl/granctl_options.hh"

namespace granflow::granctl {

/// Runs the view. On a terminal without --frames/--json it redraws in place
/// until SIGINT/SIGTERM; otherwise it prints --frames frames (default 1)
/// one after the other (--json: one JSON line each) and returns. Returns the
/// exit code: 0, or 69 if no frame arrived within --timeout.
int watch(dds::Participant& participant, const GranctlOptions& options);

}  // namespace granflow::granctl
