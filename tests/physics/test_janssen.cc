// Verification 6: Janssen saturation. With frictional walls (mu_w) at x = 0
// and x = W (periodic in y), the basal sigma_zz of a settled column saturates
// with the fill height H as
//   sigma_b(H) = rho g lambda (1 - exp(-H / lambda)),  lambda = W / (2 mu_w K_J),
// K_J = sigma_xx / sigma_zz. We fit lambda to the basal stresses of several
// fills and compare it with Janssen's estimate using K_J measured in the column.
#include <gtest/gtest.h>

#include "scenes.hh"

namespace granflow {
namespace {

constexpr double kWidth = 20, kWallMu = 0.5, kPhi = 0.6;

struct Settled {
  double basal;  ///< -sigma_zz at the base, width average
  double k_j;    ///< sigma_xx / sigma_zz, mean over the full cells of the middle third of the fill
};

Settled settle(double fill) {
  Scene s = test::column(kWidth, fill, 2.5, kWallMu);
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  const Grid& g = solver.grid();
  double ratio = 0;
  int count = 0;
  for (int k = 0; k < g.nz; ++k) {
    if (g.cell_z(k) < fill / 3 || g.cell_z(k) > 2 * fill / 3) continue;
    for (int i = 0; i < g.nx; ++i) {
      const double* sg = &solver.stress()[6 * g.cell(i, 0, k)];
      ratio += sg[0] / sg[2];
      ++count;
    }
  }
  return {-test::basal_szz(solver), ratio / count};
}

/// Least-squares lambda of sigma_b(H) = rho g lambda (1 - exp(-H/lambda)), golden-section search.
double fit_lambda(const std::vector<double>& fills, const std::vector<double>& basal) {
  const double rho_g = kSolidDensity * kPhi;
  auto cost = [&](double lambda) {
    double sum = 0;
    for (size_t n = 0; n < fills.size(); ++n) {
      const double model = rho_g * lambda * (1 - std::exp(-fills[n] / lambda));
      sum += (model - basal[n]) * (model - basal[n]);
    }
    return sum;
  };
  double a = 1, b = 1000;
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 200; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    (cost(c) < cost(d) ? b : a) = cost(c) < cost(d) ? d : c;
  }
  return 0.5 * (a + b);
}

TEST(Janssen, BasalStressSaturatesWithJanssenLength) {
  const std::vector<double> fills = {10, 20, 40, 60, 90, 120};
  std::vector<double> basal;
  double k_sum = 0;
  for (double H : fills) {
    const Settled st = settle(H);
    basal.push_back(st.basal);
    k_sum += st.k_j;
    std::printf("H %5.1f: basal -szz %.3f (hydrostatic %.3f), K_J %.3f\n", H, st.basal, kSolidDensity * kPhi * H,
                st.k_j);
  }
  const double k_j = k_sum / fills.size();
  const double lambda_fit = fit_lambda(fills, basal);
  const double lambda_janssen = kWidth / (2 * kWallMu * k_j);
  std::printf("lambda fitted %.2f d, Janssen W/(2 mu_w K_J) = %.2f d (K_J %.3f): ratio %.3f\n", lambda_fit,
              lambda_janssen, k_j, lambda_fit / lambda_janssen);
  // Saturation: the last fill doubling adds far less than hydrostatic would.
  EXPECT_LT(basal.back() - basal[3], 0.5 * kSolidDensity * kPhi * (fills.back() - fills[3]));
  EXPECT_NEAR(lambda_fit / lambda_janssen, 1.0, 0.3);
}

}  // namespace
}  // namespace granflow
