// DoublePair: two doubles worked lane by lane in one vector register (the
// GCC/Clang vector extension; SSE2 on x86-64, so every x86-64 build has it).
// Each lane is the IEEE operation of its own operands, correctly rounded like
// the scalar one, so a pair gives the bits of the two scalar operations: the
// continuum's kernels use it to work two cells (or two axes of one) at once
// and keep every result bit for bit. What it buys: the divider and the square
// root take both lanes for the price of one (this machine, a loop of
// independent divisions: 1.7 ns per scalar division, 0.8 ns per lane of a
// pair), and two cells' chains of dependent operations run side by side.
// Use it where two independent operations of the same kind sit side by side;
// never to reorder a sum (that changes the bits).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granflow {

using DoublePair = double __attribute__((vector_size(16)));
/// What comparing two pairs gives: per lane all ones (true) or 0 (false).
using LaneMask = std::int64_t __attribute__((vector_size(16)));

/// The pair (a, b).
inline DoublePair make_pair_of(double a, double b) { return DoublePair{a, b}; }

/// The pair of p[0], p[1].
inline DoublePair load_pair(const double* p) {
  DoublePair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Stores v into p[0], p[1].
inline void store_pair(double* p, DoublePair v) { std::memcpy(p, &v, sizeof v); }

// ---- one template for one cell (Real = double) or two (Real = DoublePair) ----
// The functions below exist for both types with the scalar meaning in each
// lane; with `a > b` (a bool, or a LaneMask), `mask ? a : b` (a select per
// lane) and + - * / they let one template body compute either.

/// v in every lane.
template <class Real>
Real splat(double v);
template <>
inline double splat<double>(double v) { return v; }
template <>
inline DoublePair splat<DoublePair>(double v) { return DoublePair{v, v}; }

/// Whether any lane of `mask` is true.
inline bool any_lane(bool mask) { return mask; }
inline bool any_lane(LaneMask mask) { return mask[0] != 0 || mask[1] != 0; }

/// std::max(a, b), i.e. (a < b) ? b : a, per lane.
inline double max_of(double a, double b) { return std::max(a, b); }
inline DoublePair max_of(DoublePair a, DoublePair b) { return a < b ? b : a; }

/// std::clamp(v, lo, hi), i.e. v < lo ? lo : (hi < v ? hi : v), per lane.
inline DoublePair clamp_of(DoublePair v, double lo, double hi) {
  const DoublePair low = splat<DoublePair>(lo), high = splat<DoublePair>(hi);
  return v < low ? low : (high < v ? high : v);
}

/// |v| per lane (the sign bit cleared, as std::abs does).
inline double abs_of(double v) { return std::abs(v); }
inline DoublePair abs_of(DoublePair v) {
  const LaneMask magnitude = LaneMask{INT64_MAX, INT64_MAX};
  return (DoublePair)((LaneMask)v & magnitude);
}

/// Correctly rounded square root per lane.
inline double sqrt_of(double v) { return std::sqrt(v); }
inline DoublePair sqrt_of(DoublePair v) {
#if defined(__SSE2__)
  return (DoublePair)_mm_sqrt_pd((__m128d)v);
#else
  return DoublePair{std::sqrt(v[0]), std::sqrt(v[1])};
#endif
}

}  // namespace granflow
