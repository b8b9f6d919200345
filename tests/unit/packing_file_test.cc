// Packing files: the DEM reference packing loads; a LAMMPS dump with columns in
// an unusual order loads right; malformed files and particles outside the
// container or cutting a wall are DataErrors naming the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>
#include <string>

#include "io/packing_file.hh"
#include "model/errors.hh"
#include "model/packing/packing_generator.hh"
#include "model/packing/packing_metrics.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kDemPacking = GRANFLOW_SOURCE_DIR "/config/packings/packing_W40.txt";  // the DEM pile, shipped
constexpr PackingContainer kW40{40, 8, 50};

/// The DataError message of reading `text` as a packing, "" if it loads.
std::string error_of(const std::string& text, PackingContainer c = {10, 4, 20}) {
  test::TempDir tmp;
  const std::string path = tmp.write("p.txt", text);
  try {
    read_packing_file(path, c);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(PackingFile, DemReferenceLoads) {
  ASSERT_TRUE(std::filesystem::exists(kDemPacking)) << kDemPacking;
  const Particles p = read_packing_file(kDemPacking, kW40);
  ASSERT_EQ(p.size(), 14784u);
  const double mean = std::accumulate(p.diameter.begin(), p.diameter.end(), 0.0) / p.size();
  EXPECT_NEAR(mean, 1.0004, 5e-5);
  EXPECT_EQ(p.id.front(), 0);
  EXPECT_EQ(p.id.back(), 14783);
  EXPECT_NEAR(p.x[0], 0.53699152, 1e-12);
  EXPECT_NEAR(p.diameter[0], 1.07399060, 1e-12);
}

TEST(PackingFile, GeneratedPackingHasTheDemsOrder) {
  // Same container and fill as the DEM's bulk; Q6 over the same region.
  const Particles dem = read_packing_file(kDemPacking, kW40);
  PackingRequest q;
  q.width = 40, q.depth = 8, q.fill_height = 20;
  const Particles gen = generate_packing(q);
  const PackingRegion bulk{5, 35, 5, 15};
  const double q6_dem = global_q6(dem, {40, 8}, bulk), q6_gen = global_q6(gen, {40, 8}, bulk);
  const double phi_dem = packing_fraction(dem, {40, 8}, bulk), phi_gen = packing_fraction(gen, {40, 8}, bulk);
  std::printf("Q6: generated %.4f, DEM %.4f; bulk phi: generated %.4f, DEM %.4f\n", q6_gen, q6_dem, phi_gen, phi_dem);
  EXPECT_LT(q6_gen, 0.05);
  EXPECT_NEAR(q6_gen, q6_dem, 0.015);
  EXPECT_NEAR(phi_gen, phi_dem, 0.015);
}

TEST(PackingFile, LammpsDumpWithUnusualColumnOrder) {
  const Particles p =
      read_packing_file(GRANFLOW_SOURCE_DIR "/tests/unit/data/lammps_unusual_columns.dump", {10, 4, 20});
  ASSERT_EQ(p.size(), 4u);
  // ITEM: ATOMS radius zs id type ys xs, box 10 x 4 x 20.
  EXPECT_EQ(p.id[0], 7);
  EXPECT_DOUBLE_EQ(p.x[0], 0.5);
  EXPECT_DOUBLE_EQ(p.y[0], 1.0);
  EXPECT_DOUBLE_EQ(p.z[0], 0.5);
  EXPECT_DOUBLE_EQ(p.diameter[0], 1.0);
  EXPECT_EQ(p.id[1], 3);
  EXPECT_DOUBLE_EQ(p.x[1], 5.0);
  EXPECT_DOUBLE_EQ(p.diameter[1], 0.9);
  EXPECT_EQ(p.id[2], 12);
  EXPECT_DOUBLE_EQ(p.x[2], 9.45);
  EXPECT_DOUBLE_EQ(p.z[2], 10.0);
  EXPECT_DOUBLE_EQ(p.diameter[2], 1.1);
  EXPECT_EQ(p.id[3], 1);
  EXPECT_DOUBLE_EQ(p.z[3], 0.51);  // touches the base by 0.01 d: allowed
}

TEST(PackingFile, PlainTextWithComments) {
  test::TempDir tmp;
  const std::string path = tmp.write("p.txt", "# a packing\n\n1 2 0.5 1.0  # first\n2.0 -0.5 3 0.9\n");
  const Particles p = read_packing_file(path, {10, 4, 20});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.id[1], 1);
  EXPECT_DOUBLE_EQ(p.y[1], 3.5);  // periodic y wrapped into [0, depth)
}

TEST(PackingFile, BadNumberNamesTheLine) {
  const std::string e = error_of("1 1 1 1\n2 2 2 1\n3 x3 3 1\n");
  EXPECT_NE(e.find("p.txt:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("x3"), std::string::npos) << e;
}

TEST(PackingFile, WrongColumnCountNamesTheLine) {
  const std::string e = error_of("1 1 1 1\n2 2 2\n");
  EXPECT_NE(e.find("p.txt:2:"), std::string::npos) << e;
}

TEST(PackingFile, MissingColumnNamesTheHeader) {
  const std::string e = error_of(
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 4\n0 20\n"
      "ITEM: ATOMS id x y z\n1 1 1 1\n");
  EXPECT_NE(e.find("p.txt:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("diameter or radius"), std::string::npos) << e;
}

TEST(PackingFile, TooFewAtoms) {
  const std::string e = error_of("ITEM: NUMBER OF ATOMS\n3\nITEM: ATOMS x y z diameter\n1 1 1 1\n2 2 2 1\n");
  EXPECT_NE(e.find("p.txt:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("2 of 3 atoms"), std::string::npos) << e;
}

TEST(PackingFile, TooManyAtoms) {
  const std::string e = error_of("ITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS x y z diameter\n1 1 1 1\n2 2 2 1\n");
  EXPECT_NE(e.find("p.txt:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("more atoms"), std::string::npos) << e;
}

TEST(PackingFile, CentreOutsideTheContainer) {
  const std::string e = error_of("1 1 1 1\n10.2 1 1 1\n");
  EXPECT_NE(e.find("p.txt:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside"), std::string::npos) << e;
  EXPECT_NE(error_of("1 1 -0.1 1\n").find("p.txt:1:"), std::string::npos);
  EXPECT_NE(error_of("1 1 21 1\n").find("p.txt:1:"), std::string::npos);
}

TEST(PackingFile, CuttingAWallIsAnError) {
  // 0.1 d into the wall x = 0, the wall x = width and the base.
  EXPECT_NE(error_of("5 1 5 1\n0.4 1 5 1\n").find("p.txt:2:"), std::string::npos);
  EXPECT_NE(error_of("5 1 5 1\n5 1 7 1\n9.6 1 5 1\n").find("p.txt:3:"), std::string::npos);
  const std::string e = error_of("5 1 0.4 1\n");
  EXPECT_NE(e.find("p.txt:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("base"), std::string::npos) << e;
  // Touching by 0.002 d, as in the DEM packing, is fine.
  EXPECT_EQ(error_of("0.498 1 0.498 1\n9.502 1 5 1\n"), "");
}

TEST(PackingFile, EmptyOrMissingFile) {
  EXPECT_NE(error_of("# nothing\n").find("no particles"), std::string::npos);
  EXPECT_THROW(read_packing_file("/nonexistent/p.txt", {10, 4, 20}), DataError);
}

}  // namespace
}  // namespace granflow
