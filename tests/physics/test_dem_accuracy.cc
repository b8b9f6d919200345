// The DEM accuracy guard (issue 14): the regression guard of every change to
// the model. The real `granflow run` drains the DEM reference silo
// (config/silo_w40.toml, the DEM's own pile) with the scene defaults, and the
// real `granflow compare` measures it against the LAMMPS reference of
// config/reference/dem/ (docs/compare.md: fields time-averaged over the
// windows from 5 tau, the discharge rate a least-squares slope from 5 tau).
//
// Bounds: the errors docs/benchmarks.md and docs/calibration.md claim at the
// defaults, plus a stated margin. A default that drifts (mu_0 0.40 -> 0.30),
// or a change of the numerics that costs accuracy, fails it.
//
//   6 d (20 tau), claimed (the nonlocal rheology, issue 12; a discrete step
//   per 0.2 d of strain-made overlap, issue 11): velocity (flowing cells)
//   0.2069, phi 0.0118, stress 0.1165, discharge -0.3 %.
//   Margins: +0.02 on velocity and stress, +0.005 on phi (the 0.02 of the
//   issue is larger than the phi error itself), 3 % on the discharge:
//   |error| <= 3.3 %.
//   4, 8, 10 d (12, 10, 8 tau; the DEM drained that long), the Beverloo
//   check of docs/calibration.md: discharge within 10 % of the DEM's over the
//   same interval (5 tau to the end; 10 d measures -8.75 %). Their
//   field errors (measured at the defaults, listed in docs/benchmarks.md)
//   are held to the same margins as the 6 d ones: the model is also judged
//   on scenes it was not calibrated on.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/process.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

/// What `granflow compare --json` says of one drained width.
struct Errors {
  double velocity_flowing = 0, phi = 0, stress = 0;  ///< overall (time-averaged) field errors
  double discharge = 0;                              ///< relative error of the rate, model / DEM - 1
  double model_rate = 0, dem_rate = 0;               ///< particles per tau
};

/// Drains silo_w40 through a slot of `width` d for `duration` tau and compares it.
Errors drain_and_compare(const test::TempDir& dir, int width, double duration) {
  const std::string src = GRANFLOW_SOURCE_DIR, tag = "D" + std::to_string(width);
  const std::string session = dir.path() + "/w40_" + tag + ".h5", json = dir.path() + "/w40_" + tag + ".json";
  const std::string dem = src + "/config/reference/dem/fields_W40_" + tag + ".txt";
  const std::string discharge = src + "/config/reference/dem/discharge_W40_" + tag + ".txt";
  const test::ProcessResult run = test::run_process(
      {GRANFLOW_BIN, "run", src + "/config/silo_w40.toml", "--duration", std::to_string(duration), "--frame-every",
       "0.1", "--set", "orifice.width=" + std::to_string(width), "--quiet", "--out", session});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const test::ProcessResult cmp =
      test::run_process({GRANFLOW_BIN, "compare", session, "--dem", dem, "--discharge", discharge, "--until",
                         std::to_string(duration), "--json", json});
  EXPECT_EQ(cmp.exit_code, 0) << cmp.err;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& m = j.at("overall").at("metrics");
  Errors e;
  e.velocity_flowing = m.at("velocity_flowing").at("value").get<double>();
  e.phi = m.at("phi").at("value").get<double>();
  e.stress = m.at("stress").at("value").get<double>();
  e.discharge = j.at("discharge").at("relative_error").get<double>();
  e.model_rate = j.at("discharge").at("model_rate").get<double>();
  e.dem_rate = j.at("discharge").at("dem_rate").get<double>();
  std::printf("D = %d d, %g tau: velocity %.4f, phi %.4f, stress %.4f, discharge %.2f vs DEM %.2f per tau (%+.4f)\n",
              width, duration, e.velocity_flowing, e.phi, e.stress, e.model_rate, e.dem_rate, e.discharge);
  return e;
}

/// One width's claimed errors (docs/benchmarks.md, "The DEM accuracy guard")
/// and the drain it is measured on.
struct Claim {
  int width;                 ///< slot width, d
  double duration;           ///< tau (as long as the DEM drained)
  double velocity, phi, stress;  ///< claimed overall field errors
  double discharge_bound;    ///< |relative rate error| allowed (claim + 3 %, at most 10 % where met)
};

/// Bounds: claim + 0.02 on velocity and stress, + 0.005 on phi.
void check(const Claim& c, const Errors& e) {
  EXPECT_LE(e.velocity_flowing, c.velocity + 0.02) << "velocity error at D = " << c.width;
  EXPECT_LE(e.phi, c.phi + 0.005) << "phi error at D = " << c.width;
  EXPECT_LE(e.stress, c.stress + 0.02) << "stress error at D = " << c.width;
  EXPECT_LE(std::abs(e.discharge), c.discharge_bound) << "discharge error at D = " << c.width;
}

TEST(DemAccuracy, ReferenceSiloWithinTheClaimedErrors) {
  test::TempDir dir;
  const Claim d6{6, 20.0, 0.2069, 0.0118, 0.1165, 0.003 + 0.03};
  check(d6, drain_and_compare(dir, d6.width, d6.duration));
}

TEST(DemAccuracy, OtherSlotWidthsWithinTheClaimedErrors) {
  test::TempDir dir;
  // A claim moves only where the defaults measure better or equal
  // (docs/benchmarks.md). With the saturating friction (nonlocal.delta_mu
  // 0.26) 4 d velocity measures 0.2521, 8 d phi and stress 0.0146 and
  // 0.1272, 10 d velocity and phi 0.1473 and 0.0161; they keep the claims of
  // before.
  for (const Claim& c : {Claim{4, 12.0, 0.2507, 0.0146, 0.1581, 0.10}, Claim{8, 10.0, 0.1671, 0.0144, 0.1267, 0.10},
                         Claim{10, 8.0, 0.1402, 0.0155, 0.1244, 0.10}})
    check(c, drain_and_compare(dir, c.width, c.duration));
}

}  // namespace
}  // namespace granflow
