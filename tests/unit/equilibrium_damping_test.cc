// EquilibriumDamping (model/continuum/equilibrium_damping.hh): the Rayleigh
// quotient of one step's motion recovers the frequency of a single mode, lies
// between the frequencies of a mixed motion, and is kept when the motion has
// no positive stiffness.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/continuum/equilibrium_damping.hh"

namespace granflow {
namespace {

// Three nodes, independent springs per component: the force after a step of
// velocity v changes by -dt k v (a node's stiffness k, its mass m).
struct Springs {
  std::vector<double> mass{2.0, 2.0, 2.0};
  std::vector<double> stiffness;  // per node, m g / d
  std::vector<double> force_after(const std::vector<double>& force, const std::vector<double>& v, double dt) const {
    std::vector<double> f = force;
    for (size_t q = 0; q < f.size(); ++q) f[q] -= dt * stiffness[q / 3] * v[q];
    return f;
  }
};

TEST(EquilibriumDamping, NoneBeforeTheFirstQuotient) {
  EquilibriumDamping d;
  EXPECT_EQ(d.damping(), 0.0);
  d.update(std::vector<double>(9, 1.0), {1.0, 1.0, 1.0}, 0.01);  // nothing remembered yet
  EXPECT_EQ(d.damping(), 0.0);
}

TEST(EquilibriumDamping, OneModeGivesItsFrequencyTimesTheStep) {
  const Springs s{{2.0, 2.0, 2.0}, {50.0, 50.0, 50.0}};  // omega = sqrt(k / m) = 5 per tau
  const double dt = 0.01;
  const std::vector<double> v{0.3, -0.1, 0.7, 0.2, 0.0, -0.4, 1.0, 0.5, 0.1};
  const std::vector<double> f0{1.0, 2.0, -3.0, 0.5, 0.0, 4.0, -1.0, 2.0, 1.0};
  EquilibriumDamping d;
  d.remember(v, f0);
  d.update(s.force_after(f0, v, dt), s.mass, dt);
  EXPECT_NEAR(d.damping(), 5.0 * dt, 1e-12);
}

TEST(EquilibriumDamping, MixedMotionLiesBetweenItsModes) {
  const Springs s{{2.0, 2.0, 2.0}, {2.0, 50.0, 200.0}};  // omega 1, 5, 10 per tau
  const double dt = 0.01;
  const std::vector<double> v(9, 1.0), f0(9, 0.0);
  EquilibriumDamping d;
  d.remember(v, f0);
  d.update(s.force_after(f0, v, dt), s.mass, dt);
  // Equal motion of every node: omega^2 = mean k / m = 42 per tau^2.
  EXPECT_NEAR(d.damping(), std::sqrt(42.0) * dt, 1e-12);
  EXPECT_GT(d.damping(), 1.0 * dt);
  EXPECT_LT(d.damping(), 10.0 * dt);
}

TEST(EquilibriumDamping, KeepsTheLastValueWithoutPositiveStiffnessAndClamps) {
  const double dt = 0.01;
  const std::vector<double> v(9, 1.0), f0(9, 0.0);
  EquilibriumDamping d;
  d.remember(v, f0);
  d.update(Springs{{2.0, 2.0, 2.0}, {50.0, 50.0, 50.0}}.force_after(f0, v, dt), {2.0, 2.0, 2.0}, dt);
  const double before = d.damping();
  d.remember(v, f0);
  d.update(Springs{{2.0, 2.0, 2.0}, {-50.0, -50.0, -50.0}}.force_after(f0, v, dt), {2.0, 2.0, 2.0}, dt);
  EXPECT_EQ(d.damping(), before);  // softening (plastic flow): no quotient
  d.remember(std::vector<double>(9, 0.0), f0);
  d.update(f0, {2.0, 2.0, 2.0}, dt);
  EXPECT_EQ(d.damping(), before);  // no motion
  d.remember(v, f0);
  d.update(Springs{{2.0, 2.0, 2.0}, {2e8, 2e8, 2e8}}.force_after(f0, v, dt), {2.0, 2.0, 2.0}, dt);
  EXPECT_EQ(d.damping(), 0.5);  // omega dt = 100: at most half the velocity per step
}

}  // namespace
}  // namespace granflow
