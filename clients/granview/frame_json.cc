#include "granview/frame_json.hh"

#include <cmath>
#include <limits>

#include "granctl/field_slice.hh"
#include "granctl/json_object.hh"

namespace granflow::granview {

using granctl::JsonObject;
using granctl::WatchField;

namespace {

constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();

/// The y-mean of a per-cell scalar array at column i, row k.
double y_mean(const granflow::FieldFrame& f, const std::vector<float>& a, std::size_t i, std::size_t k) {
  double sum = 0;
  for (std::size_t j = 0; j < f.ny(); ++j) sum += a[(k * f.ny() + j) * f.nx() + i];
  return sum / double(f.ny());
}

struct EncodedSlice {
  std::string data;  ///< base64 float32
  double low = NAN, high = NAN;
};

EncodedSlice encode(const granctl::FieldSlice& slice) {
  std::vector<float> values(slice.values.size());
  EncodedSlice out;
  double low = INFINITY, high = -INFINITY;
  for (std::size_t c = 0; c < values.size(); ++c) {
    const double v = slice.values[c];
    values[c] = std::isfinite(v) ? float(v) : nan_f;
    if (std::isfinite(v)) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (low <= high) {
    out.low = low;
    out.high = high;
  }
  out.data = base64(values.data(), values.size() * sizeof(float));
  return out;
}

}  // namespace

std::string base64(const void* bytes, std::size_t size) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* in = static_cast<const unsigned char*>(bytes);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += alphabet[v >> 18];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += alphabet[v & 63];
  }
  if (i + 1 == size) {
    const unsigned v = in[i] << 16;
    out += alphabet[v >> 18];
    out += alphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8);
    out += alphabet[v >> 18];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::vector<float> surface_heights(const granflow::FieldFrame& f) {
  const std::size_t nx = f.nx(), nz = f.nz(), cells = nx * f.ny() * nz;
  const bool level_set = f.surface().size() == cells;
  const std::vector<float>& a = level_set ? f.surface() : f.phi();
  // g(k) < 0 inside the material, > 0 above it.
  const auto g = [&](std::size_t i, std::size_t k) { return level_set ? y_mean(f, a, i, k) : 0.3 - y_mean(f, a, i, k); };
  std::vector<float> heights(nx, nan_f);
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t k = nz; k-- > 0;) {
      const double below = g(i, k);
      if (below >= 0) continue;  // cell k is above the surface: look lower
      const double zc = f.origin()[2] + (double(k) + 0.5) * f.h();
      if (k + 1 == nz) {
        heights[i] = float(f.origin()[2] + double(nz) * f.h());  // full to the top
      } else {
        const double above = g(i, k + 1);
        heights[i] = float(zc + f.h() * (-below) / (above - below));
      }
      break;
    }
  }
  return heights;
}

std::string frame_json(const granflow::FieldFrame& frame) {
  const granctl::FieldSlice phi_slice = granctl::slice_of(frame, WatchField::phi);
  const auto phi = encode(phi_slice);
  const auto speed = encode(granctl::slice_of(frame, WatchField::speed));
  const auto pressure = encode(granctl::slice_of(frame, WatchField::pressure));
  const std::vector<float> surface = surface_heights(frame);
  const std::vector<float> solid(phi_slice.solid.begin(), phi_slice.solid.end());
  JsonObject j;
  j.add("unit", frame.unit())
      .add("step", static_cast<std::uint64_t>(frame.step()))
      .add("sim_time", frame.sim_time())
      .add("nx", static_cast<std::uint64_t>(frame.nx()))
      .add("ny", static_cast<std::uint64_t>(frame.ny()))
      .add("nz", static_cast<std::uint64_t>(frame.nz()))
      .add("h", frame.h())
      .add("origin_x", frame.origin()[0])
      .add("origin_z", frame.origin()[2])
      .add("phi", phi.data)
      .add("phi_min", phi.low)
      .add("phi_max", phi.high)
      .add("speed", speed.data)
      .add("speed_min", speed.low)
      .add("speed_max", speed.high)
      .add("pressure", pressure.data)
      .add("pressure_min", pressure.low)
      .add("pressure_max", pressure.high)
      .add("surface", base64(surface.data(), surface.size() * sizeof(float)))
      .add("solid", base64(solid.data(), solid.size() * sizeof(float)));
  return j.str();
}

}  // namespace granflow::granview
