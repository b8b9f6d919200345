// command_request: the JSON body a page POSTs to /api/units/<unit>/command,
// turned into a BoundaryCommand. Accepted shapes (DEM units):
//   {"kind": "orifice_open", "width": 6}   width in d; 0 or absent keeps the current width
//   {"kind": "orifice_close"}
//   {"kind": "push", "speed": 0.05}        plate speed in sqrt(g d), + is up (required)
//   {"kind": "pause"} {"kind": "resume"} {"kind": "reset"}
// Ranges are the daemon's to check (it alone knows the scene): granview
// passes on any finite number, and the daemon's rejection reaches the page.
#pragma once

#include <string>

#include "granflow.h"

namespace granflow::granview {

/// Parses `body`. Throws DataError saying what is wrong (not JSON, not an
/// object, unknown kind, a missing or non-finite number, unknown keys).
granflow::BoundaryCommand parse_command_request(const std::string& body);

}  // namespace granflow::granview
