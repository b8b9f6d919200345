// DoublePair (model/double_pair.hh) promises the bits of the scalar
// operations in each lane; the continuum's kernels that take two cells at once
// rely on it (same results as main's one-cell loops, bit for bit). Here each
// lane of the pair forms is compared bitwise with the scalar form: the helper
// functions on the values where their meaning is delicate (signed zeros,
// infinities, NaN), and the templated per-cell kernels (elastic trial,
// pressure and shear stress, local fluidity) on random cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "model/continuum/fluidity.hh"
#include "model/continuum/stress_update.hh"
#include "model/continuum/yield_law.hh"
#include "model/double_pair.hh"

namespace granflow {
namespace {

/// a and b have the same bits (so NaN equals NaN, and -0 differs from +0).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Values where max, clamp and abs are easily got wrong.
std::vector<double> awkward_values() {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  return {0.0, -0.0, 1.0, -1.0, 0.5, 1.5, -2.5, 1e-300, -1e-300, inf, -inf, nan, 1e300, 0.1};
}

TEST(DoublePair, HelpersHaveTheScalarBitsInEachLane) {
  const std::vector<double> values = awkward_values();
  for (double a : values)
    for (double b : values) {
      const DoublePair x = make_pair_of(a, b), y = make_pair_of(b, a);
      const DoublePair max = max_of(x, y), clamp = clamp_of(x, 0.0, 1.0), abs = abs_of(x), root = sqrt_of(abs);
      const DoublePair sum = x + y, quotient = x / y;
      EXPECT_TRUE(same_bits(max[0], std::max(a, b)) && same_bits(max[1], std::max(b, a))) << a << " " << b;
      EXPECT_TRUE(same_bits(clamp[0], std::clamp(a, 0.0, 1.0)) || std::isnan(a)) << a;
      EXPECT_TRUE(same_bits(abs[0], std::abs(a)) && same_bits(abs[1], std::abs(b))) << a << " " << b;
      EXPECT_TRUE(same_bits(root[0], std::sqrt(std::abs(a))) || std::isnan(a)) << a;
      EXPECT_TRUE(same_bits(sum[0], a + b) || std::isnan(a + b)) << a << " " << b;
      EXPECT_TRUE(same_bits(quotient[1], b / a) || std::isnan(b / a)) << a << " " << b;
      EXPECT_EQ(any_lane(x > y), a > b || b > a);
    }
}

/// A random cell: old stress, velocity gradient (plane or 3D) and packing.
struct RandomCell {
  double stress[6], L[9], phi;
};

std::vector<RandomCell> random_cells(int count) {
  std::mt19937_64 rng(20240611);
  // Mostly compressed, sheared around the yield friction (mu_s ~ 0.4); a few in tension.
  std::uniform_real_distribution<double> pressure(-2.0, 40.0), deviator(-0.45, 0.45), rate(-0.01, 0.01),
      packing(0.5, 0.64);
  std::vector<RandomCell> cells(count);
  for (int n = 0; n < count; ++n) {
    RandomCell& c = cells[n];
    const double p = pressure(rng);
    for (int q = 0; q < 6; ++q) c.stress[q] = (q < 3 ? -p : 0.0) + std::abs(p) * deviator(rng);
    for (int q = 0; q < 9; ++q) c.L[q] = (n % 2 == 0 && q % 3 == 1) ? 0.0 : rate(rng);  // every other cell plane
    c.phi = packing(rng);
  }
  return cells;
}

TEST(DoublePair, CellKernelsOfTwoCellsHaveTheBitsOfOne) {
  const ElasticModuli moduli{2.0e4, 1.0e4};
  const double dt = 0.0131;
  const YieldLaw yield(YieldParams{});
  const std::vector<RandomCell> cells = random_cells(400);
  int compared = 0, flowing = 0;
  for (double delta_mu : {0.0, 0.26}) {
    NonlocalParams law;
    law.delta_mu = delta_mu;
    for (size_t n = 0; n + 1 < cells.size(); n += 2) {
      const RandomCell &one = cells[n], &two = cells[n + 1];
      // Scalar: each cell alone (the local fluidity only where the trial p > 0, as in the solver).
      double scalar_trial[2][6], scalar_rotated[2][6], scalar_g[2], scalar_xi[2], scalar_mu[2];
      bool compressed = true;
      for (int lane = 0; lane < 2; ++lane) {
        const RandomCell& c = lane == 0 ? one : two;
        SymTensor old;
        std::copy_n(c.stress, 6, old.begin());
        const ElasticTrial e = elastic_trial(old, c.L, dt, moduli);
        std::copy_n(e.trial.begin(), 6, scalar_trial[lane]);
        std::copy_n(e.rotated.begin(), 6, scalar_rotated[lane]);
        const double p = pressure(e.trial);
        compressed = compressed && p > 0.0;
        const LocalFluidity local =
            local_fluidity(law, shear_stress(e.trial) / p, yield.mu_y(c.phi), p, moduli.shear, dt);
        scalar_g[lane] = local.g_loc;
        scalar_xi[lane] = local.inv_xi2;
        scalar_mu[lane] = local.mu;
      }
      // Pair: both cells at once.
      DoublePair L[9], old[6], Q[9], D[6], rotated[6], trial[6];
      for (int q = 0; q < 9; ++q) L[q] = make_pair_of(one.L[q], two.L[q]);
      for (int q = 0; q < 6; ++q) old[q] = make_pair_of(one.stress[q], two.stress[q]);
      rotation_and_strain_rate_of(L, dt, Q, D);
      elastic_trial_of(old, Q, D, dt, moduli, rotated, trial);
      const DoublePair p = pressure_of(trial);
      const LocalFluidityOf<DoublePair> local =
          local_fluidity(law, shear_stress_of(trial) / p, make_pair_of(yield.mu_y(one.phi), yield.mu_y(two.phi)), p,
                         moduli.shear, dt);
      for (int lane = 0; lane < 2; ++lane) {
        for (int q = 0; q < 6; ++q) {
          EXPECT_TRUE(same_bits(trial[q][lane], scalar_trial[lane][q])) << "cell " << n + lane << " trial " << q;
          EXPECT_TRUE(same_bits(rotated[q][lane], scalar_rotated[lane][q])) << "cell " << n + lane << " rotated " << q;
        }
        if (!compressed) continue;
        ++compared;
        EXPECT_TRUE(same_bits(local.g_loc[lane], scalar_g[lane])) << "cell " << n + lane << " g_loc";
        EXPECT_TRUE(same_bits(local.inv_xi2[lane], scalar_xi[lane])) << "cell " << n + lane << " 1/xi^2";
        EXPECT_TRUE(same_bits(local.mu[lane], scalar_mu[lane])) << "cell " << n + lane << " mu";
        if (scalar_g[lane] > 0) ++flowing;
      }
    }
  }
  // Enough cells of both kinds: flowing (mu_trial > mu_s) and creeping.
  EXPECT_GT(compared, 300);
  EXPECT_GT(flowing, 50);
  EXPECT_LT(flowing, compared - 50);
}

}  // namespace
}  // namespace granflow
