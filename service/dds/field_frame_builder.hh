// FieldFrame from the model: the same values, order and sign as the session
// file's /frames/* (docs/session.md), since both come from RunModel::frame();
// only the transport differs (float32 sequences in a DDS sample).
#pragma once

#include <string>

#include "granflow.h"
#include "io/session_writer.hh"
#include "model/grid.hh"

namespace granflow::dds {

/// Fills `out` (its sequences keep their capacity between calls) with the
/// fields of `frame` on `grid`, for `unit`.
void fill_field_frame(granflow::FieldFrame& out, const std::string& unit, const Grid& grid, const FrameView& frame);

}  // namespace granflow::dds
