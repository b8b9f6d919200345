// Packing generator (issue 3, verification 6): a small silo (20 x 6, filled to
// 20 d, ~2600 particles) is a static random packing: bulk packing fraction
// 0.58-0.62, largest overlap < 0.02 d, layering at the walls, no lattice order
// (global Q6 far below a crystal's), and the same seed gives the bitwise same
// packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/packing/packing_generator.hh"
#include "model/packing/packing_metrics.hh"

namespace granflow {
namespace {

PackingRequest small_silo(std::uint64_t seed = 1) {
  PackingRequest q;
  q.width = 20, q.depth = 6, q.fill_height = 20, q.seed = seed;
  return q;
}

const Particles& packing() {
  static const Particles p = generate_packing(small_silo());
  return p;
}

constexpr PackingBox kBox{20, 6};
constexpr std::uint64_t kSeed1Fingerprint = 0x425cff8f665f3feeULL;  // of the 8 x 4 x 6 request below
constexpr PackingRegion kBulk{4, 16, 4, 16};  // away from walls, base and top

TEST(PackingGenerator, BulkPackingFraction) {
  const double phi = packing_fraction(packing(), kBox, kBulk);
  RecordProperty("bulk_phi", std::to_string(phi));
  std::printf("bulk phi %.4f, %zu particles\n", phi, packing().size());
  EXPECT_GE(phi, 0.58);
  EXPECT_LE(phi, 0.62);
}

TEST(PackingGenerator, OverlapsSmallAndInside) {
  const double worst = max_overlap(packing(), kBox);
  std::printf("max overlap %.5f d\n", worst);
  EXPECT_LT(worst, 0.02);
  for (size_t i = 0; i < packing().size(); ++i) {
    ASSERT_LE(packing().z[i], 20.0);
    ASSERT_GE(packing().y[i], 0.0);
    ASSERT_LT(packing().y[i], 6.0);
    ASSERT_GE(packing().diameter[i], 0.9);
    ASSERT_LE(packing().diameter[i], 1.1);
  }
}

TEST(PackingGenerator, FillsToTheFillHeight) {
  double top = 0;
  for (double z : packing().z) top = std::max(top, z);
  EXPECT_GT(top, 19.0);
  const double phi_top = packing_fraction(packing(), kBox, {4, 16, 17, 19});
  EXPECT_GT(phi_top, 0.5);
}

TEST(PackingGenerator, SameSeedSamePackingBitwise) {
  const Particles again = generate_packing(small_silo());
  ASSERT_EQ(again.size(), packing().size());
  EXPECT_TRUE(again.x == packing().x && again.y == packing().y && again.z == packing().z &&
              again.diameter == packing().diameter && again.id == packing().id);
}

TEST(PackingGenerator, OtherSeedOtherPacking) {
  const Particles other = generate_packing(small_silo(2));
  EXPECT_FALSE(other.size() == packing().size() && other.x == packing().x);
  const double phi = packing_fraction(other, kBox, kBulk);
  EXPECT_GE(phi, 0.58);
  EXPECT_LE(phi, 0.62);
}

TEST(PackingGenerator, NoLatticeOrder) {
  const double q6 = global_q6(packing(), kBox, kBulk);
  std::printf("global Q6 %.4f (FCC 0.575)\n", q6);
  EXPECT_LT(q6, 0.1);
}

TEST(PackingMetrics, Q6OfACrystalIsHigh) {
  // FCC of touching unit spheres: cubic cell a = sqrt(2), 4 sites per cell.
  Particles p;
  const double a = std::sqrt(2.0);
  const int n = 6;
  const double off[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& o : off)
          p.add(1 + a * (i + o[0]), a * (j + o[1]), 1 + a * (k + o[2]), 1.0, static_cast<std::int64_t>(p.size()));
  const PackingBox box{2 + a * n, a * n};
  EXPECT_NEAR(global_q6(p, box, {3, box.width - 3, 3, a * n - 2}), 0.575, 0.01);
}

TEST(PackingGenerator, LayeringAtTheWalls) {
  const auto profile = wall_profile(packing(), kBox, 2, 18, 0.05, 80);  // phi on planes 0 .. 4 d from a wall
  const auto peak = std::max_element(profile.begin(), profile.begin() + 20);  // within 1 d
  const double at = 0.05 * static_cast<double>(peak - profile.begin());
  const double bulk = packing_fraction(packing(), kBox, kBulk);
  const double dip = *std::min_element(profile.begin() + 16, profile.begin() + 26);  // 0.8 .. 1.3 d
  std::printf("wall peak phi %.3f at %.2f d, dip %.3f, bulk %.3f\n", *peak, at, dip, bulk);
  EXPECT_NEAR(at, 0.55, 0.2);
  EXPECT_GT(*peak, 1.05 * bulk);
  EXPECT_LT(dip, 0.9 * bulk);
}

TEST(PackingGenerator, Monodisperse) {
  PackingRequest q = small_silo();
  q.diameter_min = q.diameter_max = 1.0;
  const Particles p = generate_packing(q);
  const double phi = packing_fraction(p, kBox, kBulk);
  std::printf("monodisperse bulk phi %.4f, Q6 %.4f\n", phi, global_q6(p, kBox, kBulk));
  EXPECT_GE(phi, 0.58);
  EXPECT_LE(phi, 0.62);
  EXPECT_LT(max_overlap(p, kBox), 0.02);
  EXPECT_LT(global_q6(p, kBox, kBulk), 0.1);
}

/// FNV-1a over the bytes of every array.
std::uint64_t fingerprint(const Particles& p) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&](const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  };
  for (const auto* a : {&p.x, &p.y, &p.z, &p.diameter}) mix(a->data(), a->size() * sizeof(double));
  mix(p.id.data(), p.id.size() * sizeof(std::int64_t));
  return h;
}

TEST(PackingGenerator, KnownPackingOfSeed1) {
  // A change here changes every generated packing: bump kGeneratorVersion in
  // service/io/packing_cache.cc so cached packings are regenerated.
  PackingRequest q;
  q.width = 8, q.depth = 4, q.fill_height = 6, q.seed = 1;
  const Particles p = generate_packing(q);
  std::printf("fingerprint %016llx, %zu particles\n", static_cast<unsigned long long>(fingerprint(p)), p.size());
  EXPECT_EQ(fingerprint(p), kSeed1Fingerprint);
}

TEST(PackingGenerator, OptionalSettlingStopsAtRest) {
  // A small pile (10 x 4, filled to 10 d) given up to 60 tau (15000 steps of
  // 0.004 tau) of settling under gravity: rest (every speed below 0.02
  // sqrt(g d)) is tested from 8 tau on, so it stops early and is static when
  // it stops (measured: 7318 steps, 29 tau). (Before, the rest test started after the cap whenever
  // settle_time < 8 tau, and the test asserted the cap.)
  PackingRequest q;
  q.width = 10, q.depth = 4, q.fill_height = 10, q.seed = 1;
  q.settle_time = 60;
  PackingStats st;
  const Particles p = generate_packing(q, &st);
  const PackingBox box{10, 4};
  const double phi = packing_fraction(p, box, {2, 8, 2, 8});
  std::printf("settled: %d steps, max speed %.4f at the end, bulk phi %.4f, max overlap %.4f, %zu particles\n",
              st.settle_steps, st.settle_max_speed, phi, max_overlap(p, box), p.size());
  EXPECT_GE(st.settle_steps, 2000);
  EXPECT_LT(st.settle_steps, 15000) << "ran to the cap: never at rest";
  EXPECT_LT(st.settle_max_speed, 0.02);
  EXPECT_GE(phi, 0.56);
  EXPECT_LE(phi, 0.64);
  EXPECT_LT(max_overlap(p, box), 0.02);
}

TEST(PackingGenerator, ImpossibleRequestThrows) {
  PackingRequest q = small_silo();
  q.depth = 2;
  EXPECT_ANY_THROW(generate_packing(q));
  q = small_silo();
  q.diameter_min = 1.2;
  EXPECT_ANY_THROW(generate_packing(q));
}

}  // namespace
}  // namespace granflow
