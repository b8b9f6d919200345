// `granflow compare` on real sessions: a 6 tau silo_w40 run against the shipped
// 6 d DEM reference (windows 0-2, 2-4, 4-6 via --until 6; overall from 4) gives
// finite metrics and a discharge rate within a factor 1.5 of the DEM's; a
// session shorter than the compared windows, too few frames, and a grid that
// does not map (h = 2) are errors (65) saying what differs; a coarser grid
// (h = 5 = 2 x 2.5 d) is compared on every reference cell; --against compares
// with another session on the DEM's cells (itself: exactly 0); --cells writes
// the overall fields per cell, from which the flowing velocity error recomputes.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "integration/run_binaries.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kW40 = GRANFLOW_SOURCE_DIR "/config/silo_w40.toml";
const std::string kFields = GRANFLOW_SOURCE_DIR "/config/reference/dem/fields_W40_D6.txt";
const std::string kDischarge = GRANFLOW_SOURCE_DIR "/config/reference/dem/discharge_W40_D6.txt";

using test::granflow;
using test::python;

TEST(Compare, SiloW40AgainstDem) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("w40.h5"), json = tmp.file("cmp.json");
  auto r = granflow({"run", kW40, "--duration", "6", "--frame-every", "0.1", "--out", h5, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::string cells = tmp.file("cells.txt");
  r = granflow({"compare", h5, "--dem", kFields, "--discharge", kDischarge, "--until", "6", "--from", "4", "--json",
                json, "--cells", cells});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("discharge rate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("avg 4-6"), std::string::npos) << r.out;

  const auto check = python(R"(
import json, math, sys
j = json.load(open(sys.argv[1]))
assert [w["t_start"] for w in j["windows"]] == [0, 2, 4], j["windows"]
assert j["overall"]["window_starts"] == [4]
for m in [w["metrics"] for w in j["windows"]] + [j["overall"]["metrics"]]:
    for k in ("velocity_material", "velocity_flowing", "phi", "stress", "stress_xx", "stress_zz", "stress_xz"):
        assert m[k]["cells"] > 100 and math.isfinite(m[k]["value"]) and m[k]["value"] >= 0, (k, m[k])
for w in j["windows"]:
    assert w["frames"] == 20, w
d = j["discharge"]
assert 60 < d["dem_rate"] < 90, d
assert 1 / 1.5 < d["model_rate"] / d["dem_rate"] < 1.5, d
assert abs(d["relative_error"] - (d["model_rate"] / d["dem_rate"] - 1)) < 1e-4, d
# The cell table (--cells) holds the overall fields: the flowing velocity error
# recomputed from its columns is the JSON's, and the shares add up to 1.
rows = [l.split() for l in open(sys.argv[2]) if not l.startswith("#")]
assert len(rows) == 16 * 20, len(rows)
num = den = shares = 0.0
flowing = 0
for r in rows:
    assert len(r) == 20, r
    if r[16] != "1":
        assert r[19] == "nan", r
        continue
    vx_m, vx_r, vz_m, vz_r = map(float, r[6:10])
    num += (vx_m - vx_r) ** 2 + (vz_m - vz_r) ** 2
    den += vx_r ** 2 + vz_r ** 2
    shares += float(r[19])
    flowing += 1
v = j["overall"]["metrics"]["velocity_flowing"]
assert flowing == v["cells"], (flowing, v)
assert abs(math.sqrt(num / den) - v["value"]) < 1e-4, (math.sqrt(num / den), v)
assert abs(shares - 1) < 1e-4, shares
)",
                            {json, cells});
  EXPECT_EQ(check.exit_code, 0) << check.err;

  // All 15 DEM windows (to 30 tau) without --until: the session is too short.
  r = granflow({"compare", h5, "--dem", kFields});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("session ends at t = 6 tau but DEM window (6, 8]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--until"), std::string::npos) << r.err;

  // The default --from 5 leaves no window among 0-2 .. 4-6 for the overall comparison.
  r = granflow({"compare", h5, "--dem", kFields, "--until", "6"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_NE(r.err.find("--from 5"), std::string::npos) << r.err;
}

TEST(Compare, TooFewFramesNamesTheWindow) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("c.h5");
  auto r = granflow({"run", kW40, "--duration", "2", "--frame-every", "0.25", "--set", "discrete.enabled=false",
                     "--out", h5, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = granflow({"compare", h5, "--dem", kFields, "--discharge", kDischarge, "--until", "2", "--from", "0"});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("window (0, 2] has 8 session frames, fewer than the 20 required"), std::string::npos) << r.err;
}

TEST(Compare, MismatchedGridSaysWhatDiffers) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("h2.h5");
  auto r = granflow({"run", kW40, "--duration", "0.5", "--set", "discrete.enabled=false", "--set", "grid.h=2.0",
                     "--out", h5, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = granflow({"compare", h5, "--dem", kFields, "--until", "2"});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("h = 2 d does not divide the reference cell 2.5 d"), std::string::npos) << r.err;
}

TEST(Compare, CoarserGridIsComparedOnEveryReferenceCell) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("h5.h5"), json = tmp.file("h5.json");
  auto r = granflow({"run", kW40, "--duration", "2", "--frame-every", "0.1", "--set", "discrete.enabled=false",
                     "--set", "grid.h=5", "--out", h5, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = granflow({"compare", h5, "--dem", kFields, "--until", "2", "--from", "0", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = python(R"(
import json, math, sys
j = json.load(open(sys.argv[1]))
g = j["grid"]
assert g["model_h"] == 5 and g["reference_cells_per_model_cell"] == 2 and g["model_cells_per_reference_cell"] == 1, g
m = j["overall"]["metrics"]
# The same cells as a 2.5 d model would be compared on (the DEM's selection): 16 x 20 reference cells.
assert m["velocity_material"]["cells"] > 200 and m["phi"]["cells"] > 150, m
for k in ("velocity_material", "phi", "stress"):
    assert math.isfinite(m[k]["value"]) and m[k]["value"] >= 0, (k, m[k])
)",
                            {json});
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

TEST(Compare, AgainstAnotherSessionOnTheDemCells) {
  // --against: the reference is another session's fields on the DEM file's
  // cells and windows (the grid-convergence check of issue 12). A session
  // against itself differs by exactly 0; h = 2.5 against h = 5 by more.
  test::TempDir tmp;
  const std::string fine = tmp.file("fine.h5"), coarse = tmp.file("coarse.h5"), self = tmp.file("self.json"),
                    cross = tmp.file("cross.json");
  for (const auto& [out, h] : {std::pair{fine, "2.5"}, std::pair{coarse, "5"}}) {
    const auto r = granflow({"run", kW40, "--duration", "2", "--frame-every", "0.1", "--set", "discrete.enabled=false",
                             "--set", std::string("grid.h=") + h, "--out", out, "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  auto r = granflow({"compare", fine, "--against", fine, "--dem", kFields, "--until", "2", "--from", "0", "--json", self});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("against " + fine), std::string::npos) << r.out;
  r = granflow({"compare", fine, "--against", coarse, "--dem", kFields, "--until", "2", "--from", "0", "--json", cross});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = python(R"(
import json, math, sys
s, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert s["against"] == s["session"] and c["against"].endswith("coarse.h5"), (s["against"], c["against"])
for k in ("velocity_material", "phi", "stress"):
    assert s["overall"]["metrics"][k]["value"] == 0 and s["overall"]["metrics"][k]["cells"] > 100, (k, s["overall"])
    assert c["overall"]["metrics"][k]["value"] > 0 and math.isfinite(c["overall"]["metrics"][k]["value"]), (k, c)
assert s["discharge"] is None  # continuum-alone sessions count no particles
)",
                            {self, cross});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  // Coupled sessions: the reference rate is the other session's (itself: exactly 0).
  const std::string coupled = tmp.file("coupled.h5"), longer = tmp.file("longer.h5"), rates = tmp.file("rates.json");
  for (const auto& [out, duration] : {std::pair{coupled, "2"}, std::pair{longer, "4"}}) {
    const auto run = granflow({"run", kW40, "--duration", duration, "--frame-every", "0.1", "--out", out, "-q"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  r = granflow({"compare", coupled, "--against", coupled, "--dem", kFields, "--until", "2", "--from", "0",
                "--rate-from", "0.5", "--json", rates});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rate_check = python(R"(
import json, sys
d = json.load(open(sys.argv[1]))["discharge"]
assert d is not None and d["model_rate"] > 0 and d["relative_error"] == 0 and d["dem_points"] == d["model_points"], d
)",
                                 {rates});
  EXPECT_EQ(rate_check.exit_code, 0) << rate_check.err;
  // A session that does not cover the windows is named (either one), and one whose grid does not map.
  r = granflow({"compare", longer, "--against", coupled, "--dem", kFields, "--until", "4", "--from", "0"});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find(coupled + ": the session ends at t = 2 tau"), std::string::npos) << r.err;
  const std::string odd = tmp.file("odd.h5");
  r = granflow({"run", kW40, "--duration", "2", "--frame-every", "0.1", "--set", "discrete.enabled=false", "--set",
                "grid.h=2", "--out", odd, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = granflow({"compare", fine, "--against", odd, "--dem", kFields, "--until", "2", "--from", "0"});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find(odd + " (--against): grids differ"), std::string::npos) << r.err;
}

TEST(Compare, HelpHasAnExample) {
  const auto r = granflow({"compare", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Example"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--until"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace granflow
