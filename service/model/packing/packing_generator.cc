#include "model/packing/packing_generator.hh"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "model/errors.hh"
#include "model/packing/sphere_bins.hh"

namespace granflow {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// splitmix64: a tiny, portable PRNG (same numbers on every platform).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed ^ 0x6a09e667f3bcc909ULL) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  std::uint64_t state_;
};

/// Settling model, in m, g, d units (mass of a sphere = diameter^3).
constexpr double kStiffness = 2000.0;      // normal spring, m g / d
constexpr double kDampingRatio = 0.45;     // of a contact (restitution ~0.2)
constexpr double kTimeStep = 0.004;        // tau (~10 steps per contact)
constexpr double kDrag = 0.05;             // background drag, 1 / tau
constexpr double kRestSpeed = 0.02;        // at rest when every speed is below this, sqrt(g d)
constexpr double kMinSettleTime = 8.0;     // tau before testing for rest
constexpr double kDilutePhi = 0.20;        // packing fraction of the shrunk random start
constexpr double kNominalPhi = 0.585;      // solid volume placed per volume below the fill height
constexpr int kGrowthStages = 40;          // steps of the sphere growth back to size
constexpr int kGrowthSweeps = 6;           // most relaxation sweeps per growth stage
constexpr double kGrowthTarget = 0.02;     // growth stage done below this overlap, d
constexpr double kRelaxTarget = 0.005;     // relaxation stops below this overlap, d
constexpr int kMaxRelaxSweeps = 400;
constexpr double kRelaxFactor = 0.8;       // fraction of an overlap removed per sweep

/// The state of the settling spheres (SoA), kept in cell order for locality.
struct State {
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, r, m;
  size_t size() const { return x.size(); }
  void resize(size_t n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &r, &m}) v->assign(n, 0.0);
  }
  void permute(const std::vector<std::int32_t>& order) {
    std::vector<double> tmp(size());
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &r, &m}) {
      for (size_t k = 0; k < order.size(); ++k) tmp[k] = (*v)[order[k]];
      v->swap(tmp);
    }
  }
};

void check(const PackingRequest& q) {
  const auto bad = [](const char* what) { throw ConfigError(std::string("packing generator: ") + what); };
  if (!(q.diameter_min > 0) || !(q.diameter_max >= q.diameter_min) || !std::isfinite(q.diameter_max))
    bad("diameters must satisfy 0 < diameter_min <= diameter_max");
  if (!(q.width >= 3 * q.diameter_max) || !std::isfinite(q.width)) bad("width must be >= 3 diameter_max");
  if (!(q.depth >= 3 * q.diameter_max) || !std::isfinite(q.depth)) bad("depth must be >= 3 diameter_max");
  if (!(q.fill_height >= q.diameter_max) || !std::isfinite(q.fill_height))
    bad("fill_height must be >= diameter_max");
  if (!(q.friction >= 0) || !(q.settle_time >= 0)) bad("friction and settle_time must be >= 0");
}

/// Cube root by Newton's method (only + * /, so the same bits on every libm).
double portable_cbrt(double v) {
  double x = v > 1 ? v : 1;
  for (int k = 0; k < 200; ++k) {
    const double next = x - (x * x * x - v) / (3 * x * x);
    if (next == x) break;
    x = next;
  }
  return x;
}

/// Mean of d^3 for d uniform in [a, b].
double mean_cube(double a, double b) { return b > a ? (b * b * b * b - a * a * a * a) / (4 * (b - a)) : a * a * a; }

/// Random sequential placement without overlap below column_top (raised if too crowded).
void place(const PackingRequest& q, Random& rng, State& s, double& column_top) {
  const size_t n = s.size();
  const double cell = q.diameter_max;
  const int nx = std::max(1, static_cast<int>(q.width / cell)), ny = std::max(3, static_cast<int>(q.depth / cell));
  std::vector<std::vector<std::int32_t>> grid;
  const auto index = [&](double x, double y, double z) {
    const int ix = std::clamp(static_cast<int>(x / q.width * nx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(y / q.depth * ny), 0, ny - 1);
    const int iz = std::max(0, static_cast<int>(z / cell));
    return std::array<int, 3>{ix, iy, iz};
  };
  const auto cell_of = [&](int ix, int iy, int iz) -> std::vector<std::int32_t>& {
    const size_t c = (static_cast<size_t>(iz) * ny + iy) * nx + ix;
    if (c >= grid.size()) grid.resize(c + 1 + static_cast<size_t>(nx) * ny * 8);
    return grid[c];
  };
  for (size_t i = 0; i < n; ++i) {
    const double ri = s.r[i];
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 5000 == 0) column_top += cell;  // crowded: use more height
      const double x = rng.uniform(ri, q.width - ri), y = rng.uniform(0, q.depth);
      const double z = rng.uniform(ri, column_top);  // sphere tops may stick out: the lid is above
      const auto [ix, iy, iz] = index(x, y, z);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int jx = ix + dx, jy = (iy + dy + ny) % ny, jz = iz + dz;
            if (jx < 0 || jx >= nx || jz < 0) continue;
            for (std::int32_t j : cell_of(jx, jy, jz)) {
              double ey = s.y[j] - y;
              if (ey > q.depth / 2) ey -= q.depth;
              else if (ey < -q.depth / 2) ey += q.depth;
              const double ex = s.x[j] - x, ez = s.z[j] - z, reach = ri + s.r[j];
              if (ex * ex + ey * ey + ez * ez < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      s.x[i] = x, s.y[i] = y, s.z[i] = z;
      cell_of(ix, iy, iz).push_back(static_cast<std::int32_t>(i));
      break;
    }
  }
}

/// Damped soft-sphere dynamics under gravity until at rest or settle_time.
/// Rest (every speed below kRestSpeed) is tested from kMinSettleTime on, or
/// from half of settle_time when that is shorter (the bounds were 8 tau and
/// settle_time, so a settling under 8 tau never tested for rest; in practice
/// a pile rattles above kRestSpeed for longer than that: a 10 x 4 x 10 d pile
/// comes to rest after 29 tau). Returns the steps run; `max_speed` is the
/// largest speed at the last step, sqrt(g d).
int settle(const PackingRequest& q, State& s, double column_top, double& max_speed) {
  const size_t n = s.size();
  SphereBins bins(q.width, q.depth, column_top + 2 * q.diameter_max, q.diameter_max);
  const double mu = q.friction, W = q.width;
  const int max_steps = static_cast<int>(std::ceil(q.settle_time / kTimeStep));
  const int min_steps = std::min(static_cast<int>(kMinSettleTime / kTimeStep), max_steps / 2);
  const double damp = 2 * kDampingRatio * std::sqrt(kStiffness);  // times sqrt(m_eff)
  int step = 0;
  double vmax2 = 0;
  for (; step < max_steps; ++step) {
    if (step % 50 == 0) {  // keep memory order close to cell order
      bins.build(s.x.data(), s.y.data(), s.z.data(), n);
      s.permute(bins.order());
    }
    bins.build(s.x.data(), s.y.data(), s.z.data(), n);
    for (size_t i = 0; i < n; ++i) {
      s.fx[i] = -kDrag * s.m[i] * s.vx[i];
      s.fy[i] = -kDrag * s.m[i] * s.vy[i];
      s.fz[i] = -kDrag * s.m[i] * s.vz[i] - s.m[i];
    }
    // One contact: normal spring-dashpot, tangential viscous friction capped at mu Fn.
    const auto contact = [&](double nx, double ny, double nz, double overlap, double m_eff, double rvx, double rvy,
                             double rvz, double& fx, double& fy, double& fz) {
      const double vn = rvx * nx + rvy * ny + rvz * nz;  // > 0: approaching
      const double c = damp * std::sqrt(m_eff);
      const double fn = std::max(0.0, kStiffness * overlap + c * vn);
      const double tx = rvx - vn * nx, ty = rvy - vn * ny, tz = rvz - vn * nz;
      const double vt = std::sqrt(tx * tx + ty * ty + tz * tz);
      const double ct = vt > 0 ? std::min(c, mu * fn / vt) : 0.0;
      fx = -fn * nx - ct * tx, fy = -fn * ny - ct * ty, fz = -fn * nz - ct * tz;  // on the first body
    };
    bins.for_each_pair(s.x.data(), s.y.data(), s.z.data(), [&](int i, int j, double dx, double dy, double dz) {
      const double reach = s.r[i] + s.r[j], d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= reach * reach) return;
      const double dist = std::sqrt(d2), inv = 1 / dist;
      double fx, fy, fz;
      contact(dx * inv, dy * inv, dz * inv, reach - dist, s.m[i] * s.m[j] / (s.m[i] + s.m[j]), s.vx[i] - s.vx[j],
              s.vy[i] - s.vy[j], s.vz[i] - s.vz[j], fx, fy, fz);
      s.fx[i] += fx, s.fy[i] += fy, s.fz[i] += fz;
      s.fx[j] -= fx, s.fy[j] -= fy, s.fz[j] -= fz;
    });
    vmax2 = 0;
    for (size_t i = 0; i < n; ++i) {
      double fx, fy, fz;
      const double ri = s.r[i];
      if (s.x[i] < ri) {
        contact(-1, 0, 0, ri - s.x[i], s.m[i], s.vx[i], s.vy[i], s.vz[i], fx, fy, fz);
        s.fx[i] += fx, s.fy[i] += fy, s.fz[i] += fz;
      }
      if (s.x[i] > W - ri) {
        contact(1, 0, 0, s.x[i] - (W - ri), s.m[i], s.vx[i], s.vy[i], s.vz[i], fx, fy, fz);
        s.fx[i] += fx, s.fy[i] += fy, s.fz[i] += fz;
      }
      if (s.z[i] < ri) {
        contact(0, 0, -1, ri - s.z[i], s.m[i], s.vx[i], s.vy[i], s.vz[i], fx, fy, fz);
        s.fx[i] += fx, s.fy[i] += fy, s.fz[i] += fz;
      }
      const double a = kTimeStep / s.m[i];  // symplectic Euler
      s.vx[i] += a * s.fx[i], s.vy[i] += a * s.fy[i], s.vz[i] += a * s.fz[i];
      s.x[i] += kTimeStep * s.vx[i], s.y[i] += kTimeStep * s.vy[i], s.z[i] += kTimeStep * s.vz[i];
      if (s.y[i] >= q.depth) s.y[i] -= q.depth;
      else if (s.y[i] < 0) s.y[i] += q.depth;
      vmax2 = std::max(vmax2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    }
    if (step >= min_steps && vmax2 < kRestSpeed * kRestSpeed) break;
  }
  max_speed = std::sqrt(vmax2);
  return step;
}

/// Overlap relaxation without gravity: pairs pushed apart along their normal by
/// kRelaxFactor times the overlap (shared), walls and the lid push alone.
/// Returns the sweeps run; `worst` is the largest overlap before the last sweep.
int relax(const PackingRequest& q, State& s, double top, int max_sweeps, double target, double& worst) {
  const size_t n = s.size();
  SphereBins bins(q.width, q.depth, top, q.diameter_max);
  for (int sweep = 0;; ++sweep) {
    bins.build(s.x.data(), s.y.data(), s.z.data(), n);
    worst = 0;
    // Gauss-Seidel: each push applied at once (converges far faster than all together).
    bins.for_each_pair(s.x.data(), s.y.data(), s.z.data(), [&](int i, int j, double dx, double dy, double dz) {
      const double reach = s.r[i] + s.r[j], d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= reach * reach) return;
      const double dist = std::sqrt(d2), push = 0.5 * kRelaxFactor * (reach - dist) / dist;
      worst = std::max(worst, reach - dist);
      s.x[i] -= push * dx, s.y[i] -= push * dy, s.z[i] -= push * dz;
      s.x[j] += push * dx, s.y[j] += push * dy, s.z[j] += push * dz;
    });
    for (size_t i = 0; i < n; ++i) {
      const double ri = s.r[i];
      const double wall = std::max({ri - s.x[i], s.x[i] - (q.width - ri), ri - s.z[i], s.z[i] - (top - ri)});
      worst = std::max(worst, wall);
      if (s.x[i] < ri) s.x[i] += kRelaxFactor * (ri - s.x[i]);
      if (s.x[i] > q.width - ri) s.x[i] -= kRelaxFactor * (s.x[i] - (q.width - ri));
      if (s.z[i] < ri) s.z[i] += kRelaxFactor * (ri - s.z[i]);
      if (s.z[i] > top - ri) s.z[i] -= kRelaxFactor * (s.z[i] - (top - ri));
      if (s.y[i] >= q.depth) s.y[i] -= q.depth;
      else if (s.y[i] < 0) s.y[i] += q.depth;
    }
    if (worst <= target || sweep >= max_sweeps) return sweep;
  }
}

}  // namespace

PackingRequest packing_request(const Scene& scene) {
  PackingRequest q;
  q.width = scene.container.width;
  q.depth = scene.container.depth;
  q.fill_height = scene.material.fill_height;
  q.diameter_min = scene.packing.diameter_min;
  q.diameter_max = scene.packing.diameter_max;
  q.seed = static_cast<std::uint64_t>(scene.packing.seed);
  q.friction = scene.packing.friction;
  q.settle_time = scene.packing.settle_time;
  return q;
}

Particles generate_packing(const PackingRequest& q, PackingStats* stats) {
  check(q);
  Random rng(q.seed);
  const double mean_volume = kPi / 6 * mean_cube(q.diameter_min, q.diameter_max);
  const size_t n = static_cast<size_t>(std::ceil(kNominalPhi * q.width * q.depth * q.fill_height / mean_volume));
  State s;
  s.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double d = q.diameter_max > q.diameter_min ? rng.uniform(q.diameter_min, q.diameter_max) : q.diameter_min;
    s.r[i] = d / 2, s.m[i] = d * d * d;
  }
  PackingStats st;
  st.placed = n;
  // Shrunk spheres placed at random in the fill volume, then grown back to size.
  const double shrink = portable_cbrt(kDilutePhi / kNominalPhi);
  const std::vector<double> radius = s.r;
  for (double& r : s.r) r *= shrink;
  // A lid half a diameter above the fill height keeps the centres near or below it.
  double column_top = q.fill_height;
  place(q, rng, s, column_top);
  const double lid = column_top + q.diameter_max / 2;
  double worst = 0;
  for (int stage = 1; stage <= kGrowthStages; ++stage) {
    const double scale = shrink + (1 - shrink) * stage / kGrowthStages;
    for (size_t i = 0; i < n; ++i) s.r[i] = radius[i] * scale;
    st.relax_sweeps += relax(q, s, lid, kGrowthSweeps, kGrowthTarget, worst);
  }
  if (q.settle_time > 0) {
    st.settle_steps = settle(q, s, lid, st.settle_max_speed);
  }
  // The lid stays for the last sweeps: without it the compressed top would swell.
  st.relax_sweeps += relax(q, s, lid, kMaxRelaxSweeps, kRelaxTarget, worst);
  st.max_overlap = worst;

  Particles out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i)
    if (s.z[i] <= q.fill_height) out.add(s.x[i], s.y[i], s.z[i], 2 * s.r[i], static_cast<std::int64_t>(out.size()));
  if (stats) *stats = st;
  return out;
}

}  // namespace granflow
