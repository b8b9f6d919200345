// frame_json: the compact form of one FieldFrame a browser draws: the
// y-averaged x-z slices of phi, speed (sqrt(g d)) and pressure (m g/d^2,
// compression positive), the y-mean fraction of each cell inside the pushed
// plate (solid, 0..1; the values are NaN where it is >= 0.5) and the
// free-surface height of each column (d), as base64 little-endian float32
// arrays ([nz][nx], x fastest; NaN = empty cell or plate / no surface), never
// the full 3-D frame.
#pragma once

#include <string>
#include <vector>

#include "granflow.h"

namespace granflow::granview {

/// Height (d) of the free surface over each x column: where the y-averaged
/// level set (< 0 inside) crosses zero going up, interpolated linearly;
/// without a level set in the frame, where y-mean phi crosses 0.3. NaN for
/// an empty column.
std::vector<float> surface_heights(const granflow::FieldFrame& frame);

/// `bytes` in standard base64 (RFC 4648, with padding).
std::string base64(const void* bytes, std::size_t size);

/// One JSON object: unit, step, sim_time, nx, nz, h, origin_x, origin_z,
/// phi, speed, pressure, solid, surface (base64 float32) and each slice's range.
/// Throws DataError if the frame's arrays do not match its grid.
std::string frame_json(const granflow::FieldFrame& frame);

}  // namespace granflow::granview
