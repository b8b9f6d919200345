#include "granctl/field_slice.hh"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "model/errors.hh"

namespace granflow::granctl {

FieldSlice slice_of(const granflow::FieldFrame& frame, WatchField field) {
  const std::size_t nx = frame.nx(), ny = frame.ny(), nz = frame.nz(), cells = nx * ny * nz;
  if (cells == 0 || frame.phi().size() != cells || frame.velocity().size() != 3 * cells ||
      frame.stress().size() != 6 * cells)
    throw DataError(fmt::format("FieldFrame step {}: arrays (phi {}, velocity {}, stress {}) do not match {} x {} x {} cells",
                                frame.step(), frame.phi().size(), frame.velocity().size(), frame.stress().size(), nx,
                                ny, nz));
  FieldSlice slice;
  slice.nx = nx;
  slice.nz = nz;
  slice.h = frame.h();
  slice.origin_x = frame.origin()[0];
  slice.origin_z = frame.origin()[2];
  slice.values.assign(nx * nz, 0.0);
  slice.solid.assign(nx * nz, 0.0);
  const bool has_solid = frame.solid().size() == cells;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) {
      double phi = 0, value = 0, solid = 0;
      for (std::size_t j = 0; j < ny; ++j) {
        const std::size_t c = (k * ny + j) * nx + i;
        phi += frame.phi()[c];
        if (has_solid) solid += frame.solid()[c];
        switch (field) {
          case WatchField::phi: break;
          case WatchField::speed: {
            const float* v = &frame.velocity()[3 * c];
            value += std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
            break;
          }
          case WatchField::pressure: {
            const float* s = &frame.stress()[6 * c];  // xx yy zz yz xz xy, tensile positive
            value += -(double(s[0]) + s[1] + s[2]) / 3.0;
            break;
          }
        }
      }
      phi /= double(ny);
      value /= double(ny);
      slice.solid[k * nx + i] = solid / double(ny);
      double& out = slice.values[k * nx + i];
      if (slice.is_solid(i, k)) out = std::numeric_limits<double>::quiet_NaN();
      else if (field == WatchField::phi) out = phi;
      else out = phi < empty_phi ? std::numeric_limits<double>::quiet_NaN() : value;
    }
  return slice;
}

}  // namespace granflow::granctl
