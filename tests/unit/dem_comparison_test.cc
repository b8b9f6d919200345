// The DEM comparison metrics on synthetic fields: identical fields give 0,
// known perturbations give their known errors, the sign convention (a model
// Cauchy stress equal to minus the DEM's compressive stress gives 0), the cell
// selections, the mapping of finer and coarser grids, grids that do not map, and the
// least-squares rate.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "io/dem_comparison.hh"
#include "model/errors.hh"

namespace granflow {
namespace {

constexpr int kNx = 16, kNz = 20;

/// Synthetic DEM fields: material below z index 15, flowing, with stresses.
std::vector<DemCell> dem_fields() {
  std::vector<DemCell> f(kNx * kNz);
  for (int iz = 0; iz < kNz; ++iz)
    for (int ix = 0; ix < kNx; ++ix) {
      DemCell& c = f[iz * kNx + ix];
      if (iz >= 15) {
        c = {0.0, NAN, NAN, 0, 0, 0};
        continue;
      }
      c.phi = 0.58 + 0.001 * ix;
      c.vx = 0.1 * (ix - 7.5) / 7.5;
      c.vz = -0.5 - 0.01 * iz;
      c.sxx = 10 + iz;
      c.szz = 20 + iz;
      c.sxz = 1 + 0.1 * ix;
    }
  return f;
}

DemFields dem_file(double cell = 2.5) {
  DemFields d;
  d.nx = kNx;
  d.nz = kNz;
  d.cell = cell;
  d.windows.push_back({0.0, dem_fields()});
  return d;
}

/// A session frame on grid `g` that holds `ref` (Cauchy stress = -compressive).
SessionFrame frame_of(const SessionGrid& g, const std::vector<DemCell>& ref, int ratio) {
  SessionFrame f;
  f.phi.assign(g.cells(), 0);
  f.velocity.assign(3 * g.cells(), 0);
  f.stress.assign(6 * g.cells(), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = (size_t(k) * g.ny + j) * g.nx + i;
        const DemCell& r = ref[(k / ratio) * kNx + i / ratio];
        f.phi[c] = r.phi;
        f.velocity[3 * c] = std::isnan(r.vx) ? 0 : r.vx;
        f.velocity[3 * c + 2] = std::isnan(r.vz) ? 0 : r.vz;
        f.stress[6 * c + 0] = -r.sxx;
        f.stress[6 * c + 2] = -r.szz;
        f.stress[6 * c + 4] = -r.sxz;
        f.stress[6 * c + 1] = 99;  // yy, yz, xy are not compared
      }
  return f;
}

TEST(DemComparison, IdenticalFieldsGiveZero) {
  const auto d = dem_fields();
  const FieldMetrics m = compare_fields(d, d, kNx, kNz);
  EXPECT_EQ(m.velocity_material.value, 0);
  EXPECT_EQ(m.velocity_flowing.value, 0);
  EXPECT_EQ(m.phi.value, 0);
  EXPECT_EQ(m.stress.value, 0);
  EXPECT_EQ(m.stress_xz.value, 0);
  EXPECT_EQ(m.velocity_material.cells, kNx * 15);
  EXPECT_EQ(m.phi.cells, (kNx - 2) * 14);  // ix 1..14, iz 1..14
  EXPECT_EQ(m.stress.cells, (kNx - 2) * 14);
}

TEST(DemComparison, KnownPerturbationsGiveKnownErrors) {
  const auto d = dem_fields();
  auto m = d;
  for (auto& c : m) {
    c.vx *= 1.1, c.vz *= 1.1;  // 10 % everywhere: relative L2 0.1
    c.phi += 0.02;              // mean |dphi| 0.02
    c.sxx *= 0.8;               // only xx: 20 % in xx
  }
  const FieldMetrics e = compare_fields(m, d, kNx, kNz);
  EXPECT_NEAR(e.velocity_material.value, 0.1, 1e-9);
  EXPECT_NEAR(e.velocity_flowing.value, 0.1, 1e-9);
  EXPECT_NEAR(e.phi.value, 0.02, 1e-9);
  EXPECT_NEAR(e.stress_xx.value, 0.2, 1e-9);
  EXPECT_EQ(e.stress_zz.value, 0);
  EXPECT_EQ(e.stress_xz.value, 0);
  // Combined: sqrt(sum (0.2 sxx)^2 / sum (sxx^2 + szz^2 + sxz^2)) over the interior.
  double num = 0, den = 0;
  for (int iz = 1; iz < 15; ++iz)
    for (int ix = 1; ix <= 14; ++ix) {
      const DemCell& c = d[iz * kNx + ix];
      num += 0.04 * c.sxx * c.sxx;
      den += c.sxx * c.sxx + c.szz * c.szz + c.sxz * c.sxz;
    }
  EXPECT_NEAR(e.stress.value, std::sqrt(num / den), 1e-9);
}

TEST(DemComparison, SlowAndWallCellsAreLeftOut) {
  auto d = dem_fields();
  d[5 * kNx + 8].vx = 0.01, d[5 * kNx + 8].vz = 0.0;  // slow: material, not flowing
  auto m = d;
  m[5 * kNx + 8].vx = 0.02;     // error only in the slow cell
  m[3 * kNx + 0].phi = 0.1;     // a wall cell: not interior
  m[0 * kNx + 4].szz = 1e3;     // a base cell: not interior
  const FieldMetrics e = compare_fields(m, d, kNx, kNz);
  EXPECT_GT(e.velocity_material.value, 0);
  EXPECT_EQ(e.velocity_flowing.value, 0);
  EXPECT_EQ(e.velocity_flowing.cells, kNx * 15 - 1);
  EXPECT_EQ(e.phi.value, 0);
  EXPECT_EQ(e.stress.value, 0);
}

TEST(DemComparison, TheCellTableGivesEachFlowingCellItsShareOfTheVelocityError) {
  const auto d = dem_fields();
  auto m = d;
  m[2 * kNx + 8].vz += 0.3;  // a flowing cell: 0.09 of the 0.10 sum of squares
  m[6 * kNx + 3].vx += 0.1;  // another: 0.01
  m[17 * kNx + 5].phi = 0.4; // above the material: in no metric
  m[4 * kNx + 4].sxx = NAN;  // an interior cell without model stress: in phi, not in stress
  std::istringstream table(cell_table(m, d, kNx, kNz, 2.5));
  std::string line;
  int rows = 0;
  double share_sum = 0;
  while (std::getline(table, line)) {
    if (line.empty() || line[0] == '#') continue;
    // ix iz x z, 12 field values, in_flowing in_phi in_stress, share (std::stod reads "nan").
    std::istringstream row(line);
    std::vector<double> col;
    for (std::string token; row >> token;) col.push_back(std::stod(token));
    ASSERT_EQ(col.size(), 20u) << line;
    const int ix = int(col[0]), iz = int(col[1]), flowing = int(col[16]), in_phi = int(col[17]),
              in_stress = int(col[18]);
    const double x = col[2], z = col[3], share = col[19];
    const double* v = &col[4];
    EXPECT_EQ(ix, rows % kNx) << line;
    EXPECT_EQ(iz, rows / kNx) << line;
    EXPECT_DOUBLE_EQ(x, (ix + 0.5) * 2.5);
    EXPECT_DOUBLE_EQ(z, (iz + 0.5) * 2.5);
    const DemCell& mc = m[iz * kNx + ix];
    const DemCell& dc = d[iz * kNx + ix];
    EXPECT_NEAR(v[0], mc.phi, 1e-5) << line;
    EXPECT_NEAR(v[1], dc.phi, 1e-5) << line;
    if (iz < 15) {
      EXPECT_NEAR(v[4], mc.vz, 1e-5) << line;
    }
    EXPECT_NEAR(v[7], dc.sxx, 1e-4) << line;
    // dem_fields(): material (and flowing) below iz 15; interior: off the walls and the base.
    const bool material = iz < 15, interior = material && ix >= 1 && ix <= kNx - 2 && iz >= 1;
    EXPECT_EQ(flowing, int(material)) << line;
    EXPECT_EQ(in_phi, int(interior)) << line;
    EXPECT_EQ(in_stress, int(interior && !(ix == 4 && iz == 4))) << line;  // that cell's model stress is NaN
    if (!flowing) {
      EXPECT_TRUE(std::isnan(share)) << line;
    } else {
      share_sum += share;
      const double expected = ix == 8 && iz == 2 ? 0.9 : (ix == 3 && iz == 6 ? 0.1 : 0.0);
      EXPECT_NEAR(share, expected, 1e-5) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, kNx * kNz);
  EXPECT_NEAR(share_sum, 1.0, 1e-5);
}

TEST(DemComparison, CauchyEqualToMinusDemGivesZeroOnFinerGrids) {
  // Session grids of h = 2.5 and 1.25 (r = 1, 2), ny = 1 and 3: the sign is converted.
  for (const auto& [h, ny] : {std::pair{2.5, 1}, std::pair{1.25, 3}}) {
    SessionGrid g;
    g.h = h;
    g.hy = 8.0 / ny;
    const int r = static_cast<int>(std::lround(2.5 / h));
    g.nx = kNx * r, g.ny = ny, g.nz = kNz * r + 3;  // a taller model grid is fine
    const DemFields dem = dem_file();
    const GridMapping map = map_geometry(g, dem);
    EXPECT_EQ(map.model_per_ref, r);
    EXPECT_EQ(map.ref_per_model, 1);
    WindowAverage avg(map);
    const SessionFrame f = frame_of(g, dem.windows[0].cells, r);
    for (int i = 0; i < 3; ++i) avg.add(f);
    EXPECT_EQ(avg.frames(), 3);
    const FieldMetrics e = compare_fields(avg.mean(), dem.windows[0].cells, kNx, kNz);
    EXPECT_NEAR(e.stress.value, 0, 1e-6) << "h " << h;
    EXPECT_NEAR(e.velocity_material.value, 0, 1e-6) << "h " << h;
    EXPECT_NEAR(e.phi.value, 0, 1e-6) << "h " << h;
  }
}

TEST(DemComparison, VelocityIsPhiWeighted) {
  SessionGrid g{32, 1, 40, 1.25, 8.0, {0, 0, 0}};
  const GridMapping map = map_geometry(g, dem_file());
  SessionFrame f = frame_of(g, dem_fields(), 2);
  // In reference cell (0, 0): model cells phi 0.6 moving at vz -1, the other three phi 0.2 at vz 0.
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 2; ++i) {
      const size_t c = size_t(k) * 32 + i;
      const bool first = k == 0 && i == 0;
      f.phi[c] = first ? 0.6f : 0.2f;
      f.velocity[3 * c + 2] = first ? -1.0f : 0.0f;
    }
  WindowAverage avg(map);
  avg.add(f);
  const auto mean = avg.mean();
  EXPECT_NEAR(mean[0].phi, 0.3, 1e-6);
  EXPECT_NEAR(mean[0].vz, -0.6 / 1.2, 1e-6);
}

TEST(DemComparison, GridsThatDoNotMapSayWhatDiffers) {
  const DemFields dem = dem_file();
  auto error = [&](SessionGrid g) -> std::string {
    try {
      map_geometry(g, dem);
    } catch (const DataError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({20, 1, 25, 2.0, 8.0, {0, 0, 0}}).find("h = 2 d does not divide the reference cell 2.5 d"),
            std::string::npos);
  EXPECT_NE(error({10, 1, 14, 4.0, 8.0, {0, 0, 0}}).find("h = 4 d does not divide the reference cell 2.5 d and is "
                                                         "not a multiple of it"),
            std::string::npos);
  EXPECT_NE(error({6, 1, 8, 6.25, 8.0, {0, 0, 0}}).find("is not a multiple"), std::string::npos);  // 2.5 x 2.5
  EXPECT_NE(error({7, 1, 10, 5.0, 8.0, {0, 0, 0}}).find("the model is 35 d wide"), std::string::npos);
  EXPECT_NE(error({8, 1, 9, 5.0, 8.0, {0, 0, 0}}).find("45 d high"), std::string::npos);
  EXPECT_EQ(error({8, 1, 10, 5.0, 8.0, {0, 0, 0}}), "");  // h = 2 c
  EXPECT_EQ(error({4, 1, 5, 10.0, 8.0, {0, 0, 0}}), "");  // h = 4 c
  EXPECT_NE(error({14, 1, 20, 2.5, 8.0, {0, 0, 0}}).find("the model is 35 d wide"), std::string::npos);
  EXPECT_NE(error({16, 1, 18, 2.5, 8.0, {0, 0, 0}}).find("45 d high"), std::string::npos);
  EXPECT_EQ(error({16, 1, 20, 2.5, 8.0, {0, 0, 0}}), "");
}

TEST(DemComparison, CoarserGridGivesEachReferenceCellTheModelCellContainingIt) {
  // h = 5 d = 2 c, ny = 2: model cell (i, k) holds reference cells ix = 2i, 2i+1 and iz = 2k, 2k+1.
  SessionGrid g{8, 2, 11, 5.0, 4.0, {0, 0, 0}};  // a taller model grid is fine
  const GridMapping map = map_geometry(g, dem_file());
  EXPECT_EQ(map.model_per_ref, 1);
  EXPECT_EQ(map.ref_per_model, 2);
  SessionFrame f;
  f.phi.assign(g.cells(), 0);
  f.velocity.assign(3 * g.cells(), 0);
  f.stress.assign(6 * g.cells(), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = (size_t(k) * g.ny + j) * g.nx + i;
        f.phi[c] = j == 0 ? 0.2f : 0.6f;  // layer 1 carries three times the weight of layer 0
        f.velocity[3 * c] = float(i);
        f.velocity[3 * c + 2] = j == 0 ? -1.0f : -float(k);
        f.stress[6 * c + 0] = -float(10 * k + i);  // Cauchy: tensile positive
        f.stress[6 * c + 2] = -float(j);
      }
  WindowAverage avg(map);
  avg.add(f);
  avg.add(f);
  const auto mean = avg.mean();
  ASSERT_EQ(mean.size(), size_t(kNx * kNz));
  for (int iz = 0; iz < kNz; ++iz)
    for (int ix = 0; ix < kNx; ++ix) {
      const DemCell& c = mean[iz * kNx + ix];
      const int i = ix / 2, k = iz / 2;
      ASSERT_NEAR(c.phi, 0.4, 1e-6) << ix << " " << iz;
      ASSERT_NEAR(c.vx, i, 1e-5) << ix << " " << iz;
      ASSERT_NEAR(c.vz, (0.2 * -1 + 0.6 * -k) / 0.8, 1e-5) << ix << " " << iz;
      ASSERT_NEAR(c.sxx, 10 * k + i, 1e-4) << ix << " " << iz;  // compressive positive
      ASSERT_NEAR(c.szz, 0.5, 1e-6) << ix << " " << iz;
    }
}

TEST(DemComparison, CoarserGridHoldingABlockwiseFieldGivesZero) {
  // A DEM field constant over 2 x 2 blocks, held by an h = 5 d model: no error;
  // a DEM field that varies inside the blocks: the error of the coarse sampling.
  SessionGrid g{8, 1, 10, 5.0, 8.0, {0, 0, 0}};
  auto blockwise = dem_fields();
  for (int iz = 0; iz < kNz; ++iz)
    for (int ix = 0; ix < kNx; ++ix) blockwise[iz * kNx + ix] = dem_fields()[(iz / 2 * 2) * kNx + ix / 2 * 2];
  SessionFrame f;
  f.phi.assign(g.cells(), 0);
  f.velocity.assign(3 * g.cells(), 0);
  f.stress.assign(6 * g.cells(), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = size_t(k) * g.nx + i;
      const DemCell& r = blockwise[(2 * k) * kNx + 2 * i];
      f.phi[c] = r.phi;
      f.velocity[3 * c] = std::isnan(r.vx) ? 0 : r.vx;
      f.velocity[3 * c + 2] = std::isnan(r.vz) ? 0 : r.vz;
      f.stress[6 * c + 0] = -r.sxx, f.stress[6 * c + 2] = -r.szz, f.stress[6 * c + 4] = -r.sxz;
    }
  WindowAverage avg(map_geometry(g, dem_file()));
  avg.add(f);
  const FieldMetrics same = compare_fields(avg.mean(), blockwise, kNx, kNz);
  EXPECT_NEAR(same.velocity_material.value, 0, 1e-6);
  EXPECT_NEAR(same.phi.value, 0, 1e-6);
  EXPECT_NEAR(same.stress.value, 0, 1e-6);
  const FieldMetrics finer = compare_fields(avg.mean(), dem_fields(), kNx, kNz);
  EXPECT_GT(finer.velocity_material.value, 0.001);
  EXPECT_GT(finer.phi.value, 0.0001);
  EXPECT_GT(finer.stress.value, 0.001);
}

TEST(DemComparison, TimeAverageWeightsVelocityByPhi) {
  auto a = dem_fields(), b = dem_fields();
  a[0].phi = 0.2, a[0].vz = -1, a[0].szz = 10;
  b[0].phi = 0.6, b[0].vz = 0, b[0].szz = 20;
  const auto avg = time_average({a, b});
  EXPECT_NEAR(avg[0].phi, 0.4, 1e-12);
  EXPECT_NEAR(avg[0].vz, -0.25, 1e-12);
  EXPECT_NEAR(avg[0].szz, 15, 1e-12);
  EXPECT_TRUE(std::isnan(avg[kNx * 16].vx));  // empty in both
}

TEST(DemComparison, LeastSquaresSlope) {
  std::vector<double> t, n;
  for (int i = 0; i <= 100; ++i) t.push_back(0.1 * i), n.push_back(i < 50 ? 0 : 72.0 * (0.1 * i - 5) + 3);
  const RateFit fit = least_squares_slope(t, n, 5.0, 10.0);
  EXPECT_NEAR(fit.slope, 72.0, 1e-9);
  EXPECT_EQ(fit.points, 51);
  EXPECT_TRUE(std::isnan(least_squares_slope(t, n, 20, 30).slope));
}

}  // namespace
}  // namespace granflow
