// The orifice outflow against Beverloo's law for slots, Q ~ (D - k d)^(3/2),
// and its convergence in h. A 40 d wide pile 30 d high (continuum alone,
// walls mu 0.5, one cell deep) drains through a slot of width D centred in the base; the
// rate is the mass discharged between 1.5 and 4 tau after opening, per tau.
// Checked: the rate grows with D for D = 4, 5, 6, 8, 10 d (the width is not
// rounded to the 2.5 d grid); Q^(2/3) is linear in D (Beverloo's exponent);
// the fitted k lies in 0.5 .. 3 d; and D = 6 at h = 2.5 and 1.25 agree within
// 10 %.
//
// What this checks is the boundary, not an emergent law: over the open slot
// the base caps the downward speed at sqrt(2 g a(x)), the fall from Beverloo's
// free-fall arch of span D - orifice.beverloo_k d (boundaries.hh), so the
// (D - k d)^(3/2) scaling and its independence of h are built in, and the fit
// returns about the k the boundary was given (1.3; 1.3-1.5 measured). It
// guards that the cap is applied across the slot's partly open faces the
// same way at every width and spacing. The law emerging from the model
// without the cap is issue 12's to show (nonlocal rheology, dilatancy).
#include <gtest/gtest.h>

#include <cmath>

#include "scenes.hh"

namespace granflow {
namespace {

/// The rheologies checked: the local one with the k it was calibrated with
/// (1.3; r^2 0.9954), and the default nonlocal one (k 1.2; r^2 0.9920: the
/// rheology limits how well the material above keeps up with the arch, so
/// its bound is 0.99).
struct Rheology {
  const char* name;
  double beverloo_k;
  double min_r2;
};
const Rheology kLocal{"local", 1.3, 0.995}, kNonlocal{"nonlocal", OrificeParams{}.beverloo_k, 0.99};

/// Mass rate out of the slot per unit depth, m / (tau d), over 1.5 .. 4 tau
/// after opening (the test column is one cell deep: depth = h).
double discharge_rate(double width, double h, const Rheology& rheology) {
  Scene s = test::column(40.0, 30.0, h, 0.5);
  s.material.rheology = rheology.name;
  s.orifice.beverloo_k = rheology.beverloo_k;
  s.orifice.center = 20.0;
  s.orifice.width = width;
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  solver.set_orifice_open(true);
  solver.advance_to(1.5);
  const double before = solver.discharged_mass();
  solver.advance_to(4.0);
  return (solver.discharged_mass() - before) / 2.5 / s.container.depth;
}

/// Least-squares line y = a + b x; returns {a, b, r^2}.
std::array<double, 3> line_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (size_t q = 0; q < x.size(); ++q)
    sx += x[q], sy += y[q], sxx += x[q] * x[q], sxy += x[q] * y[q], syy += y[q] * y[q];
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  const double r = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
  return {a, b, r * r};
}

TEST(Beverloo, RateGrowsWithWidthAsBeverloo) {
  for (const Rheology& rheology : {kLocal, kNonlocal}) {
    const std::vector<double> widths = {4, 5, 6, 8, 10};
    std::vector<double> rates, scaled;
    for (double d : widths) {
      rates.push_back(discharge_rate(d, 2.5, rheology));
      scaled.push_back(std::pow(rates.back(), 2.0 / 3.0));
      std::printf("%s: D = %4.1f d: %.3f m / (tau d)\n", rheology.name, d, rates.back());
    }
    for (size_t q = 1; q < rates.size(); ++q) EXPECT_GT(rates[q], rates[q - 1] * 1.05) << "D = " << widths[q];
    const auto [a, b, r2] = line_fit(widths, scaled);
    const double k = -a / b;
    std::printf("%s: Q^(2/3) = %.4f (D - %.3f d), r^2 = %.5f\n", rheology.name, b, k, r2);
    EXPECT_GT(r2, rheology.min_r2) << rheology.name;
    EXPECT_GT(k, 0.5);
    EXPECT_LT(k, 3.0);
  }
}

TEST(Beverloo, RateConvergesInH) {
  for (const Rheology& rheology : {kLocal, kNonlocal}) {
    const double coarse = discharge_rate(6.0, 2.5, rheology), fine = discharge_rate(6.0, 1.25, rheology);
    std::printf("%s: D = 6 d: %.4f m / (tau d) at h = 2.5, %.4f at h = 1.25 (ratio %.3f)\n", rheology.name, coarse,
                fine, coarse / fine);
    EXPECT_NEAR(coarse / fine, 1.0, 0.10) << rheology.name;
  }
}

}  // namespace
}  // namespace granflow
