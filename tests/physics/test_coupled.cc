// Verification of the coupled model (issue 3): particle count, a static pile
// at rest, drainage. Small generated packings (a few thousand particles).
#include <gtest/gtest.h>

#include <cmath>

#include "model/coupled_model.hh"
#include "model/packing/packing_generator.hh"
#include "scenes.hh"

namespace granflow {
namespace {

/// A silo W x 4 x 1.3 H filled to H with a generated packing, slot of width D.
Scene small_silo(double width, double fill, double slot, bool open) {
  Scene s = test::column(width, fill, 2.5, 0.5);
  s.container.depth = 4.0;
  s.orifice.center = 0.5 * width;
  s.orifice.width = slot;
  s.orifice.open = open;
  return s;
}

Particles packing_for(const Scene& s) { return generate_packing(packing_request(s)); }

TEST(Coupled, ParticleCountIsInSiloPlusDischarged) {
  const Scene s = small_silo(20.0, 16.0, 5.0, true);
  CoupledModel model(s, packing_for(s));
  const size_t initial = model.particles().size();
  ASSERT_GT(initial, 1000u);
  model.relax_to_equilibrium();
  for (double t = 0.5; t <= 6.0; t += 0.5) {
    model.advance_to(t);
    ASSERT_EQ(model.particles().size() + size_t(model.discharged()), initial) << "t = " << t;
  }
  std::printf("%zu particles, %ld discharged in 6 tau, %ld discrete steps, max overlap %.3f d\n", initial,
              model.discharged(), model.discrete_steps(), model.max_overlap());
  EXPECT_GT(model.discharged(), 50);
  // Every particle stays in the container.
  const Particles& p = model.particles();
  for (size_t n = 0; n < p.size(); ++n) {
    ASSERT_GE(p.x[n], 0.0);
    ASSERT_LE(p.x[n], s.container.width);
    ASSERT_GE(p.z[n], 0.0);
  }
}

TEST(Coupled, RecyclingKeepsTheCountAndLandsWithoutOverlap) {
  Scene s = small_silo(20.0, 16.0, 5.0, true);
  s.discrete.recycle = true;
  CoupledModel model(s, packing_for(s));
  const size_t initial = model.particles().size();
  model.relax_to_equilibrium();
  model.advance_to(4.0);
  std::printf("recycled %ld, max overlap after the last discrete step %.4f d\n", model.discharged(), model.max_overlap());
  EXPECT_EQ(model.particles().size(), initial);
  EXPECT_GT(model.discharged(), 20);
  EXPECT_LT(model.max_overlap(), 0.2);
}

TEST(Coupled, StaticPileStaysAtRest) {
  // Orifice closed, no skipping: 20 tau move no particle more than 0.05 d and
  // phi stays within 0.01 of its start.
  Scene s = small_silo(20.0, 16.0, 5.0, false);
  s.discrete.skip_rest = false;
  CoupledModel model(s, packing_for(s));
  model.relax_to_equilibrium();
  const Particles start = model.particles();
  const std::vector<double> phi0 = model.continuum().phi();
  const std::vector<double> fill0 = model.continuum().fill();
  model.advance_to(20.0);
  const Particles& end = model.particles();
  ASSERT_EQ(end.size(), start.size());
  double worst = 0;
  for (size_t n = 0; n < end.size(); ++n) {
    double dy = std::abs(end.y[n] - start.y[n]);
    dy = std::min(dy, s.container.depth - dy);
    worst = std::max(worst, std::hypot(end.x[n] - start.x[n], dy, end.z[n] - start.z[n]));
  }
  double phi_change = 0;
  for (size_t c = 0; c < phi0.size(); ++c)
    if (fill0[c] >= 1.0) phi_change = std::max(phi_change, std::abs(model.continuum().phi()[c] - phi0[c]));
  std::printf("20 tau closed: %ld discrete steps, largest particle move %.4f d, largest phi change %.4f\n",
              model.discrete_steps(), worst, phi_change);
  EXPECT_GT(model.discrete_steps(), 0);
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(phi_change, 0.01);
}

}  // namespace
}  // namespace granflow
