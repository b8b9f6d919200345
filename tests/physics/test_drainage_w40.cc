// Verification 5 of issue 3: drainage of the DEM reference silo (W = 40 d,
// depth 8, slot 6 d, from the LAMMPS packing packing_W40.txt: the shipped
// scene config/silo_w40.toml). The discharge rate must become steady (the two
// halves of 5-20 tau within 10 % of each other) and lie within 10 % of the
// DEM's 72.3 particles per tau (the defaults give 71.5: -1 %); the flowing
// zone must widen with height and its width match the DEM's (FWHM of -v_z
// 4.4, 8.5 and 16.1 d at z = 0.5, 5.5 and 10.5, from
// ../shared/reference/dem/README.md) within 25 % at each height (the default
// nonlocal rheology gives 4.0, 8.1, 13.5 d: -9 %, -5 %, -16 %; the local one
// 3.9, 9.6, 13.4 d, issue 12).
#include <gtest/gtest.h>

#include <cmath>

#include "io/packing_cache.hh"
#include "io/scene_file.hh"
#include "model/coupled_model.hh"
#include "drainage_profile.hh"

namespace granflow {
namespace {

TEST(DrainageW40, SteadyDischargeNearDemAndWideningFlowZone) {
  const Scene s = load_scene(GRANFLOW_SOURCE_DIR "/config/silo_w40.toml");
  Particles packing = initial_packing(s, "");  // the scene's packing file
  ASSERT_EQ(packing.size(), 14784u);
  CoupledModel model(s, std::move(packing));
  model.relax_to_equilibrium();
  const std::vector<double> heights = {0.5, 5.5, 10.5};
  test::DownSpeedProfiles profiles(40.0, 0.1, heights);
  std::vector<double> times, counts;
  for (int n = 1; n <= 200; ++n) {
    const double t = 0.1 * n;
    model.advance_to(t);
    times.push_back(t);
    counts.push_back(double(model.discharged()));
    if (t < 5.0 - 1e-9) continue;
    profiles.add(model.continuum());
  }
  const double rate = test::slope(times, counts, 5.0, 20.0);
  const double first = test::slope(times, counts, 5.0, 12.5), second = test::slope(times, counts, 12.5, 20.0);
  std::vector<double> widths;
  for (size_t h = 0; h < heights.size(); ++h) widths.push_back(profiles.width(h));
  std::printf("discharge %.1f per tau (DEM 72.3, ratio %.2f); halves %.1f and %.1f; %ld discrete steps\n", rate,
              rate / 72.3, first, second, model.discrete_steps());
  std::printf("FWHM of -v_z at z = 0.5, 5.5, 10.5: %.1f, %.1f, %.1f d (DEM 4.4, 8.5, 16.1); peaks %.2f %.2f %.2f\n",
              widths[0], widths[1], widths[2], profiles.peak(0), profiles.peak(1), profiles.peak(2));
  EXPECT_EQ(model.particles().size() + size_t(model.discharged()), 14784u);
  EXPECT_NEAR(first / second, 1.0, 0.1);
  EXPECT_NEAR(rate / 72.3, 1.0, 0.10);
  EXPECT_LT(widths[0], widths[1]);
  EXPECT_LT(widths[1], widths[2]);
  const double dem_widths[] = {4.4, 8.5, 16.1};
  for (size_t h = 0; h < heights.size(); ++h)
    EXPECT_NEAR(widths[h] / dem_widths[h], 1.0, 0.25) << "FWHM at z = " << heights[h] << ": " << widths[h]
                                                      << " d against the DEM's " << dem_widths[h];
}

}  // namespace
}  // namespace granflow
