// The real granflow binary on coupled scenes: particle counts per frame
// (initial = in the silo + discharged), H5MD particle snapshots that agree with
// them, the particle keys of the summary, and bad packing files (exit 65).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "support/h5_read.hh"
#include "integration/run_binaries.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kW40 = GRANFLOW_SOURCE_DIR "/config/silo_w40.toml";
const std::string kColumn = GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml";

using test::granflow;
using test::python;


TEST(CoupledRun, EmptyCellsReadPhiAndVelocityZero) {
  // silo_w40 drained 3 tau: the cells above the pile (its surface is at 42.2 d,
  // the container 50 d) and those the falling surface left hold no material
  // (level set >= h/2, fill 0): the session shows phi 0 and velocity 0 there,
  // not the model's kept phi (the scene's 0.6) or its velocity extended past
  // the surface for the level set. Cells with material read phi > 0.
  test::TempDir tmp;
  const std::string h5 = tmp.file("w40.h5");
  const auto r = granflow({"run", kW40, "--duration", "3", "--frame-every", "1", "--quiet", "--out", h5});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<double> phi = test::read_all(file.openDataSet("/frames/phi"));
  const std::vector<double> surface = test::read_all(file.openDataSet("/frames/surface"));
  const std::vector<double> velocity = test::read_all(file.openDataSet("/frames/velocity"));
  ASSERT_EQ(phi.size(), surface.size());
  ASSERT_EQ(velocity.size(), 3 * phi.size());
  const double h = 2.5;
  long empty = 0, material = 0;
  for (size_t c = 0; c < phi.size(); ++c) {
    if (surface[c] >= 0.5 * h) {
      ++empty;
      ASSERT_EQ(phi[c], 0.0) << "cell " << c << " holds no material";
      for (int q = 0; q < 3; ++q) ASSERT_EQ(velocity[3 * c + q], 0.0) << "cell " << c;
    } else if (surface[c] <= -0.5 * h) {
      ++material;
      EXPECT_GT(phi[c], 0.3) << "cell " << c << " full of material";
    }
  }
  // 16 x 20 cells, 4 frames: the top three rows (above 42.5 d) are empty in every frame.
  EXPECT_GE(empty, 3 * 16 * 4);
  EXPECT_GT(material, 10 * 16 * 4);
}

TEST(CoupledRun, PlateCellsReadSolid) {
  // silo_push_recycle_small (8 x 1 x 10 cells of 2.5 d) with its plate under
  // x = 12..18 pushed up at 1 d/tau from t = 0 to z_max = 5 d: /frames/solid
  // is each cell's fraction inside the plate at the frame's plate height
  // min(t, 5) (columns 5 and 6 wholly under it, 4 and 7 a fifth), and the
  // cells wholly inside (solid 1) read phi, velocity and stress 0; the XDMF
  // sidecar offers solid to ParaView.
  test::TempDir tmp;
  const std::string h5 = tmp.file("push.h5");
  const auto r = granflow({"run", GRANFLOW_SOURCE_DIR "/config/tests/silo_push_recycle_small.toml", "--set",
                           "push.speed=1", "--set", "push.z_max=5", "--duration", "6", "--frame-every", "1",
                           "--quiet", "--out", h5});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  ASSERT_TRUE(file.nameExists("/frames/solid")) << "no /frames/solid in the session";
  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  const std::vector<double> solid = test::read_all(file.openDataSet("/frames/solid"));
  const std::vector<double> phi = test::read_all(file.openDataSet("/frames/phi"));
  const std::vector<double> velocity = test::read_all(file.openDataSet("/frames/velocity"));
  const std::vector<double> stress = test::read_all(file.openDataSet("/frames/stress"));
  const size_t nx = 8, nz = 10, cells = nx * nz;
  ASSERT_EQ(time.size(), 7u);
  ASSERT_EQ(solid.size(), time.size() * cells);
  ASSERT_EQ(phi.size(), solid.size());
  const double cover[nx] = {0, 0, 0, 0, 0.2, 1, 1, 0.2}, h = 2.5;
  long plate = 0, material = 0;
  for (size_t f = 0; f < time.size(); ++f)
    for (size_t c = 0; c < cells; ++c) {
      const size_t i = c % nx, k = c / nx, q = f * cells + c;
      const double want = cover[i] * std::clamp((std::min(time[f], 5.0) - k * h) / h, 0.0, 1.0);
      EXPECT_NEAR(solid[q], want, 1e-4) << "frame " << f << " cell (" << i << ", " << k << ")";
      if (solid[q] >= 1.0) {
        ++plate;
        EXPECT_EQ(phi[q], 0.0) << "plate cell (" << i << ", " << k << ") of frame " << f;
        for (int n = 0; n < 3; ++n) EXPECT_EQ(velocity[3 * q + n], 0.0) << "plate cell " << c << " of frame " << f;
        for (int n = 0; n < 6; ++n) EXPECT_EQ(stress[6 * q + n], 0.0) << "plate cell " << c << " of frame " << f;
      } else if (i < 3 && k < 4) {
        ++material;  // left of the plate, in the pile: material, not solid
        EXPECT_GT(phi[q], 0.3) << "cell (" << i << ", " << k << ") of frame " << f;
      }
    }
  // Frames at t = 3, 4: row 0 of columns 5, 6; t = 5, 6: rows 0 and 1.
  EXPECT_EQ(plate, 2 * 2 + 2 * 4);
  EXPECT_EQ(material, 7 * 3 * 4);
  std::ifstream xdmf(tmp.file("push.xdmf"));
  const std::string text((std::istreambuf_iterator<char>(xdmf)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<Attribute Name=\"solid\""), std::string::npos) << "the XDMF sidecar lists no solid";
}

TEST(CoupledRun, CountsSnapshotsAndSummaryAgree) {
  // silo_w40 (the DEM pile, 14,784 particles) for 1.5 tau: particles start to
  // leave after ~1 tau, so the last snapshot has absent rows.
  test::TempDir tmp;
  const std::string h5 = tmp.file("w40.h5"), json = tmp.file("w40.json");
  const auto r = granflow({"run", kW40, "--duration", "1.5", "--frame-every", "0.1", "--particles-every", "0.5",
                           "--out", h5, "--summary-json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("14784 particles"), std::string::npos) << r.err;  // the packing was logged
  EXPECT_NE(r.err.find(" in, "), std::string::npos) << r.err;            // the progress shows the counts

  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  const std::vector<double> in = test::read_all(file.openDataSet("/frames/particles_in"));
  const std::vector<double> out = test::read_all(file.openDataSet("/frames/discharged"));
  ASSERT_EQ(time.size(), 16u);
  ASSERT_EQ(in.size(), time.size());
  ASSERT_EQ(out.size(), time.size());
  const double initial = in[0];
  EXPECT_EQ(initial, 14784);
  EXPECT_EQ(out[0], 0);
  for (size_t f = 0; f < time.size(); ++f) {
    EXPECT_EQ(in[f] + out[f], initial) << "frame " << f;  // verification 1: nothing lost or made
    if (f) {
      EXPECT_GE(out[f], out[f - 1]) << "frame " << f;
    }
  }
  EXPECT_GT(out.back(), 0) << "nothing discharged in 1.5 tau";

  // Snapshots at t = 0, 0.5, 1, 1.5; present rows (id >= 0, position finite)
  // number particles_in of the frame at the same time.
  const std::vector<double> snap_time = test::read_all(file.openDataSet("/particles/all/position/time"));
  ASSERT_EQ(snap_time, (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
  const std::vector<double> ids = test::read_all(file.openDataSet("/particles/all/id/value"));
  const std::vector<double> xyz = test::read_all(file.openDataSet("/particles/all/position/value"));
  const std::vector<double> dia = test::read_all(file.openDataSet("/particles/all/diameter/value"));
  const size_t nmax = 14784;
  ASSERT_EQ(ids.size(), snap_time.size() * nmax);
  for (size_t s = 0; s < snap_time.size(); ++s) {
    SCOPED_TRACE(testing::Message() << "snapshot " << s << " at t = " << snap_time[s]);
    size_t frame = 0;
    while (frame < time.size() && std::abs(time[frame] - snap_time[s]) > 1e-9) ++frame;
    ASSERT_LT(frame, time.size()) << "no frame at the snapshot's time";
    long present = 0;
    std::set<double> seen;
    for (size_t i = 0; i < nmax; ++i) {
      const size_t at = s * nmax + i;
      const bool here = ids[at] >= 0;
      ASSERT_EQ(here, std::isfinite(xyz[3 * at])) << "row " << i;
      ASSERT_EQ(here, std::isfinite(dia[at])) << "row " << i;
      if (!here) continue;
      ++present;
      ASSERT_TRUE(seen.insert(ids[at]).second) << "id " << ids[at] << " twice";
      ASSERT_GE(xyz[3 * at], 0.0);
      ASSERT_LE(xyz[3 * at], 40.0);
      ASSERT_GE(xyz[3 * at + 2], -0.5);
    }
    EXPECT_EQ(present, in[frame]);
  }

  // The summary: the particle keys, consistent with the session.
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "final, out = float(sys.argv[2]), float(sys.argv[3])\n"
      "assert d['status'] == 'ok', d['status']\n"
      "assert d['particles_initial'] == 14784, d\n"
      "assert d['particles_final'] == final and d['discharged'] == out, d\n"
      "assert d['particles_final'] + d['discharged'] == d['particles_initial'], d\n"
      "assert d['discrete_steps'] > 0 and 0 <= d['max_overlap'] < 0.5, d\n"
      "assert 0.5 < d['phi_mean'] < 0.65, d\n"
      "assert d['snapshots'] == 4 and d['frames'] == 16, d\n"
      "for k in ('advect', 'relax', 'deposit', 'velocity', 'stress'):\n"
      "    assert d['phases'][k] >= 0, (k, d['phases'])\n",
      {json, std::to_string(long(in.back())), std::to_string(long(out.back()))});
  EXPECT_EQ(py.exit_code, 0) << py.err;
}

TEST(CoupledRun, ContinuumRunHasNullParticleKeysAndNoSnapshots) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("c.h5"), json = tmp.file("c.json");
  const auto r = granflow({"run", kColumn, "--duration", "0.2", "--particles-every", "0.1", "--out", h5,
                           "--summary-json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--particles-every ignored"), std::string::npos) << r.err;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  EXPECT_FALSE(file.nameExists("/particles"));
  EXPECT_FALSE(file.nameExists("/frames/discharged"));
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "for k in ('particles_initial', 'particles_final', 'discharged', 'discrete_steps', 'max_overlap'):\n"
      "    assert d[k] is None, (k, d)\n"
      "assert d['snapshots'] == 0 and abs(d['phi_mean'] - 0.6) < 1e-6, d\n"
      "assert 'advect' not in d['phases'], d\n",
      {json});
  EXPECT_EQ(py.exit_code, 0) << py.err;
}

/// A broken packing file: its text, and the line stderr must name.
struct BadPacking {
  const char* label;
  const char* text;
  const char* line;  ///< ":LINE" after the file name
};

class CoupledRunBadPacking : public testing::TestWithParam<BadPacking> {};

TEST_P(CoupledRunBadPacking, Exits65NamingFileAndLine) {
  const BadPacking& b = GetParam();
  test::TempDir tmp;
  const std::string packing = tmp.write("broken.txt", b.text);
  const auto r = granflow({"run", kW40, "--duration", "0.1", "--set", "packing.source=" + packing, "--out",
                           tmp.file("never.h5")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find(packing + b.line), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("never.h5"))) << "ran on a bad packing";
}

INSTANTIATE_TEST_SUITE_P(
    Files, CoupledRunBadPacking,
    testing::Values(BadPacking{"not_a_number", "# x y z diameter\n1 1 0.5 1\n2 1 0.5 1\n3 1 abc 1\n", ":4"},
                    BadPacking{"short_line", "1 1 0.5 1\n2 1 0.5\n", ":2"},
                    BadPacking{"outside", "1 1 0.5 1\n\n45 1 0.5 1\n", ":3"},
                    BadPacking{"cuts_wall", "0.3 1 5 1\n", ":1"}),
    [](const auto& info) { return std::string(info.param.label); });

TEST(CoupledRun, MissingPackingFileExits65) {
  const auto r = granflow({"run", kW40, "--duration", "0.1", "--set", "packing.source=/nonexistent/packing.txt"});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/packing.txt"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace granflow
