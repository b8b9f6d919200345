// DEM reference files: the shipped 6 d reference loads (windows, grid, values,
// nan cells); malformed lines are DataErrors naming the file and the line.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "io/dem_reference.hh"
#include "model/errors.hh"

namespace granflow {
namespace {

const std::string kFields = GRANFLOW_SOURCE_DIR "/config/reference/dem/fields_W40_D6.txt";
const std::string kDischarge = GRANFLOW_SOURCE_DIR "/config/reference/dem/discharge_W40_D6.txt";

const std::string kHeader = "# t_window_start ix iz x_center z_center phi vx vz sxx szz sxz\n";

/// Two windows of a 2 x 2 grid of 2.5 d cells; `bad` replaces line `at` (1-based, header = 1).
std::string small_fields(int at = 0, const std::string& bad = "") {
  std::vector<std::string> lines = {
      "0 0 0 1.25 1.25 0.5 0.1 -0.2 10 20 1",  "0 1 0 3.75 1.25 0.6 0 -0.3 11 21 2",
      "0 0 1 1.25 3.75 0.0 nan nan 0 0 0",     "0 1 1 3.75 3.75 0.55 0 -0.1 5 6 -1",
      "2 0 0 1.25 1.25 0.5 0.1 -0.2 10 20 1",  "2 1 0 3.75 1.25 0.6 0 -0.3 11 21 2",
      "2 0 1 1.25 3.75 0.0 nan nan 0 0 0",     "2 1 1 3.75 3.75 0.55 0 -0.1 5 6 -1"};
  if (at >= 2) lines[at - 2] = bad;
  std::string s = kHeader;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

std::string fields_error(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_dem_fields(in, "f.txt");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(DemReference, ShippedFieldsLoad) {
  const DemFields f = read_dem_fields(kFields);
  EXPECT_EQ(f.nx, 16);
  EXPECT_EQ(f.nz, 20);
  EXPECT_NEAR(f.cell, 2.5, 1e-12);
  EXPECT_NEAR(f.window_length, 2.0, 1e-12);
  ASSERT_EQ(f.windows.size(), 15u);
  EXPECT_EQ(f.windows.front().t_start, 0.0);
  EXPECT_EQ(f.windows.back().t_start, 28.0);
  const DemCell& c = f.windows[0].cells[0];  // first data line
  EXPECT_NEAR(c.phi, 0.54601, 1e-12);
  EXPECT_NEAR(c.szz, 33.32, 1e-12);
  EXPECT_TRUE(std::isnan(f.windows[0].cells[18 * 16].vx));  // ix 0, iz 18: empty, nan
}

TEST(DemReference, ShippedDischargeLoads) {
  const DemDischarge d = read_dem_discharge(kDischarge);
  ASSERT_EQ(d.time.size(), 3001u);
  EXPECT_EQ(d.time.back(), 30.0);
  EXPECT_EQ(d.n_out.back(), 1994.0);
}

TEST(DemReference, SmallFileParses) {
  std::istringstream in(small_fields());
  const DemFields f = parse_dem_fields(in, "f.txt");
  EXPECT_EQ(f.nx, 2);
  EXPECT_EQ(f.nz, 2);
  ASSERT_EQ(f.windows.size(), 2u);
  EXPECT_EQ(f.windows[1].cells[3].sxz, -1.0);
  EXPECT_TRUE(std::isnan(f.windows[1].cells[2].vz));
}

TEST(DemReference, MalformedFieldsNameTheLine) {
  EXPECT_NE(fields_error(small_fields(3, "0 1 0 3.75 1.25 0.6 0 -0.3 11 21")).find("f.txt:3: expected 11 columns"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(4, "0 0 1 1.25 3.75 0.0 nan nan 0 zero 0")).find("f.txt:4: szz: 'zero'"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(5, "0 1 1 3.75 6.25 0.55 0 -0.1 5 6 -1")).find("f.txt:5: cell centre"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(5, "0 1 0 3.75 1.25 0.55 0 -0.1 5 6 -1")).find("f.txt:5: cell ix = 1, iz = 0"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(2, "x 0 0 1.25 1.25 0.5 0.1 -0.2 10 20 1")).find("f.txt:2: t_window_start"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(3, "0 -1 0 3.75 1.25 0.6 0 -0.3 11 21 2")).find("f.txt:3: ix"),
            std::string::npos);
  EXPECT_NE(fields_error(small_fields(6, "-1 0 0 1.25 1.25 0.5 0.1 -0.2 10 20 1")).find("f.txt:6:"),
            std::string::npos);
  EXPECT_NE(fields_error(kHeader).find("no data lines"), std::string::npos);
  // A window with a cell missing.
  std::string missing = small_fields();
  missing.erase(missing.rfind("2 1 1"));
  EXPECT_NE(fields_error(missing).find("window 2 has 3 cells"), std::string::npos) << fields_error(missing);
}

TEST(DemReference, MalformedDischargeNamesTheLine) {
  auto error = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      parse_dem_discharge(in, "d.txt");
    } catch (const DataError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error("# t N\n0 0 100 nan\n0.01 1 99 nan\n"), "");
  EXPECT_NE(error("# t N\n0 0 100 nan\n0.01 1 99\n").find("d.txt:3: expected 4 columns"), std::string::npos);
  EXPECT_NE(error("0 0 100 nan\n0 1 99 nan\n").find("d.txt:2: t 0 does not follow"), std::string::npos);
  EXPECT_NE(error("0 nan 100 nan\n").find("d.txt:1: N_out"), std::string::npos);
}

}  // namespace
}  // namespace granflow
