// The real build/bin/granflow as a child process: exit codes (sysexits), the
// messages of bad scenes and options, and a short run's session file and summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/scene_file.hh"
#include "model/grid.hh"
#include "support/h5_read.hh"
#include "integration/run_binaries.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kColumn = GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml";

using test::granflow;
using test::python;


TEST(Cli, HelpExitsZeroAndShowsDefaults) {
  const auto top = granflow({"--help"});
  EXPECT_EQ(top.exit_code, 0) << top.err;
  EXPECT_NE(top.out.find("run"), std::string::npos) << top.out;

  const auto run = granflow({"run", "--help"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  for (const char* s : {"--duration", "--set", "--out", "--frame-every", "--particles-every", "--summary-json",
                        "--quiet", "--log-level",
                        "10", "0.1", "info", "Example"})
    EXPECT_NE(run.out.find(s), std::string::npos) << s << " not in:\n" << run.out;
}

TEST(Cli, UsageErrorsExit64) {
  const std::vector<std::vector<std::string>> bad = {
      {},                                            // no subcommand
      {"frobnicate"},                                // unknown subcommand
      {"run"},                                       // no scene
      {"run", kColumn, "--bogus"},                   // unknown option
      {"run", kColumn, "--duration", "abc"},         // not a number
      {"run", kColumn, "--duration", "-1"},          // negative duration
      {"run", kColumn, "--frame-every", "0"},        // no frames
      {"run", kColumn, "--log-level", "loud"},       // unknown level
      {"run", "/nonexistent/scene.toml"},            // no such scene file
      {"run", kColumn, "--threads", "0"},            // no thread
      {"run", kColumn, "--threads", "-1"},
      {"run", kColumn, "--threads", "1e9"},
      {"run", kColumn, "--threads", "many"},
  };
  for (const auto& args : bad) {
    const auto r = granflow(args);
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    EXPECT_EQ(r.exit_code, 64) << cmd << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << cmd;
    if (cmd.find("--threads") != std::string::npos) {
      EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
    }
  }
}

/// A bad scene file: its text, and what stderr must name.
struct BadScene {
  const char* label;
  const char* text;
  const char* line;  ///< ":LINE:" after the file name
  const char* key;
};

class CliBadScene : public testing::TestWithParam<BadScene> {};

TEST_P(CliBadScene, Exits78NamingKeyFileAndLine) {
  const BadScene& b = GetParam();
  test::TempDir tmp;
  const std::string path = tmp.write("bad.toml", b.text);
  const auto r = granflow({"run", path, "--duration", "0.1", "--out", tmp.file("never.h5")});
  EXPECT_EQ(r.exit_code, 78) << r.err;
  EXPECT_NE(r.err.find(path + b.line), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(b.key), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("never.h5"))) << "ran on a bad scene";
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, CliBadScene,
    testing::Values(
        BadScene{"unknown_key", "[grid]\nh = 2.5\nspacing = 2\n", ":3:", "grid.spacing"},
        BadScene{"wrong_type", "[container]\nwidth = \"wide\"\n", ":2:", "container.width"},
        BadScene{"h_zero", "[grid]\nh = 0\n", ":2:", "grid.h"},
        BadScene{"h_negative", "# comment\n[grid]\nh = -2.5\n", ":3:", "grid.h"},
        BadScene{"orifice_outside", "[orifice]\ncenter = 149\nwidth = 8\n", ":2:", "orifice.center"},
        BadScene{"rheology", "[material]\nrheology = \"nonlocl\"\n", ":2:", "material.rheology"},
        BadScene{"syntax", "[grid\nh = 1\n", ":1:", "syntax"}),
    [](const auto& info) { return std::string(info.param.label); });

TEST(Cli, BadSetExits78) {
  for (const char* set : {"grid.h=-1", "nosuch.key=1", "grid.h=abc", "orifice.width=200",
                          "discrete.max_strain_overlap=-0.1", "discrete.relax_strain_overlap=2",
                          "material.rheology=viscous", "nonlocal.xi_max=0", "dilatancy.a_phi=-1",
                          "dilatancy.enabled=maybe"}) {
    const auto r = granflow({"run", kColumn, "--duration", "0.1", "--set", set});
    EXPECT_EQ(r.exit_code, 78) << set << "\n" << r.err;
    const std::string key = std::string(set).substr(0, std::string(set).find('='));
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string("--set ") + set), std::string::npos) << r.err;
  }
}

TEST(Cli, SceneCommandPrintsTheEffectiveScene) {
  const auto r = granflow({"scene", kColumn, "--set", "grid.h=1.25", "--set", "walls.mu=0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Scene expected = load_scene(kColumn);
  expected.grid.h = 1.25;
  expected.walls.mu = 0.2;
  const Scene printed = parse_scene(r.out, "stdout");
  EXPECT_EQ(printed.name, expected.name);
  EXPECT_EQ(printed.grid.h, 1.25);
  EXPECT_EQ(printed.walls.mu, 0.2);
  EXPECT_EQ(printed.container.width, expected.container.width);
  EXPECT_EQ(printed.orifice.center, expected.orifice.center);

  const auto bad = granflow({"scene", kColumn, "--set", "grid.h=0"});
  EXPECT_EQ(bad.exit_code, 78);
  EXPECT_NE(bad.err.find("grid.h"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.out, "");
}

TEST(Cli, ShortRunWritesTheSessionAndSummary) {
  test::TempDir tmp;
  const std::string h5 = tmp.file("tmp.h5"), json = tmp.file("tmp.json");
  const auto r = granflow({"run", kColumn, "--duration", "0.5", "--out", h5, "--summary-json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // The summary: valid JSON, status ok, the run's numbers.
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert d['status'] == 'ok', d['status']\n"
      "assert d['sim_time'] >= 0.5 and d['continuum_steps'] > 0 and d['dt'] > 0, d\n"
      "assert d['wall_seconds'] > 0 and d['frames'] == 6, d\n"
      "assert d['relax_steps'] >= 0 and d['relax_residual'] >= 0, d\n"
      "assert isinstance(d['phases'], dict) and len(d['phases']) > 0, d\n"
      "assert all(v >= 0 for v in d['phases'].values()), d\n",
      {json});
  EXPECT_EQ(py.exit_code, 0) << py.err;

  // The session: the layout of docs/session.md on the scene's grid.
  const Scene scene = load_scene(kColumn);
  H5::H5File file(h5, H5F_ACC_RDONLY);
  H5::Group grid = file.openGroup("/grid");
  const int nx = test::int_attr(grid, "nx"), ny = test::int_attr(grid, "ny"), nz = test::int_attr(grid, "nz");
  const Grid expect = Grid::for_container(scene.container.width, scene.container.depth, scene.container.height,
                                          scene.grid.h, ny);
  EXPECT_EQ(nx, expect.nx);
  EXPECT_EQ(nz, expect.nz);
  EXPECT_GE(ny, 1);
  EXPECT_DOUBLE_EQ(test::double_attr(grid, "h").at(0), expect.h);
  EXPECT_DOUBLE_EQ(test::double_attr(grid, "hy").at(0), scene.container.depth / ny);
  EXPECT_EQ(test::double_attr(grid, "origin"), (std::vector<double>{0, 0, 0}));

  // The effective scene in the file is this scene.
  const Scene stored = parse_scene(test::string_attr(file.openGroup("/scene"), "toml"), "stored");
  EXPECT_EQ(stored.name, scene.name);
  EXPECT_EQ(stored.container.width, scene.container.width);
  EXPECT_EQ(stored.material.fill_height, scene.material.fill_height);

  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  ASSERT_EQ(time.size(), 6u);  // t = 0 and every 0.1 tau to 0.5
  EXPECT_EQ(time[0], 0.0);
  for (size_t i = 1; i < time.size(); ++i) {
    EXPECT_GT(time[i], time[i - 1]);
    EXPECT_GE(time[i], 0.1 * i - 1e-12);
  }
  const std::vector<double> step = test::read_all(file.openDataSet("/frames/step"));
  ASSERT_EQ(step.size(), 6u);
  EXPECT_EQ(step[0], 0.0);
  EXPECT_GT(step.back(), step.front());

  const hsize_t T = 6, Z = nz, Y = ny, X = nx;
  EXPECT_EQ(test::dims(file.openDataSet("/frames/phi")), (std::vector<hsize_t>{T, Z, Y, X}));
  EXPECT_EQ(test::dims(file.openDataSet("/frames/velocity")), (std::vector<hsize_t>{T, Z, Y, X, 3}));
  EXPECT_EQ(test::dims(file.openDataSet("/frames/stress")), (std::vector<hsize_t>{T, Z, Y, X, 6}));
  EXPECT_EQ(test::dims(file.openDataSet("/frames/surface")), (std::vector<hsize_t>{T, Z, Y, X}));

  // phi: the scene's 0.6 in the bottom cell, nothing outside [0, 0.74].
  const std::vector<double> phi = test::read_all(file.openDataSet("/frames/phi"));
  EXPECT_NEAR(phi[0], scene.material.phi, 1e-6);
  for (double v : phi) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 0.74);
  }
  // Stress: compressive (zz < 0) at the bottom of a column at rest, finite everywhere.
  const std::vector<double> stress = test::read_all(file.openDataSet("/frames/stress"));
  EXPECT_LT(stress[2], 0.0);
  for (double v : stress) EXPECT_TRUE(std::isfinite(v));
}

TEST(Cli, QuietRunPrintsNothing) {
  test::TempDir tmp;
  const auto r = granflow({"run", kColumn, "--duration", "0.2", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "");
}

TEST(Cli, NumericalFailureExits70WithTheSummary) {
  // The relaxation cannot reach this tolerance in one step: a NumericalError.
  test::TempDir tmp;
  const std::string json = tmp.file("fail.json");
  const auto r = granflow({"run", kColumn, "--duration", "0.5", "--set", "numerics.relax_max_steps=1", "--set",
                           "numerics.relax_tolerance=1e-15", "--summary-json", json});
  EXPECT_EQ(r.exit_code, 70) << r.err;
  EXPECT_FALSE(r.err.empty());
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert d['status'] != 'ok' and len(d['status']) > 0, d\n"
      "assert d['status'].splitlines()[0] in sys.argv[2], (d['status'], sys.argv[2])\n",
      {json, r.err});
  EXPECT_EQ(py.exit_code, 0) << py.err;
}

TEST(Cli, InstabilityKeepsTheFramesWritten) {
  // After a clean start (frame 0 written), the plate is driven up faster than the
  // wave speed c_p (~54 d/tau here), which numerics.max_speed_factor = 1 reports
  // as an instability: the run must stop with exit 70, not write NaN; the frames
  // written before stay readable and the summary counts them.
  test::TempDir tmp;
  const std::string h5 = tmp.file("unstable.h5"), json = tmp.file("unstable.json");
  const auto r = granflow({"run", kColumn, "--duration", "5", "--set", "push.x_max=10", "--set", "push.speed=100",
                           "--out", h5, "--summary-json", json});
  EXPECT_EQ(r.exit_code, 70) << r.err;
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert d['status'] != 'ok' and d['status'].splitlines()[0] in sys.argv[2], d\n"
      "print(d['frames'])\n",
      {json, r.err});
  ASSERT_EQ(py.exit_code, 0) << py.err;
  const int frames = std::stoi(py.out);
  EXPECT_GE(frames, 1);
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  ASSERT_EQ(time.size(), size_t(frames));
  EXPECT_EQ(time[0], 0.0);
  EXPECT_EQ(test::dims(file.openDataSet("/frames/stress")).at(0), hsize_t(frames));
  for (double v : test::read_all(file.openDataSet("/frames/stress"))) ASSERT_TRUE(std::isfinite(v));
  for (double v : test::read_all(file.openDataSet("/frames/velocity"))) ASSERT_TRUE(std::isfinite(v));
}

TEST(Cli, AFileSizeLimitExits74AndKeepsTheFramesWritten) {
  // A write that fails (RLIMIT_FSIZE, EFBIG: as a full disk) ends the run with
  // exit 74 naming the cause and the repair, not with a crash (HDF5 1.10 used
  // to segfault at exit retrying the failed close); every frame and snapshot
  // written before the failure is in the file once repaired, complete.
  test::TempDir tmp;
  const std::string h5 = tmp.file("limited.h5"), json = tmp.file("limited.json");
  const std::string silo = GRANFLOW_SOURCE_DIR "/config/tests/silo_push_recycle_small.toml";  // coupled
  const auto r = test::run_process({"/usr/bin/prlimit", "--fsize=600000", "--", GRANFLOW_BIN, "run", silo,
                                    "--duration", "30", "--frame-every", "0.05", "--particles-every", "0.25",
                                    "--out", h5, "--summary-json", json});
  EXPECT_EQ(r.exit_code, 74) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("h5clear -s --increment " + h5), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("H5Fclose failed"), std::string::npos) << "HDF5 retried the failed close: " << r.err;
  const auto py = python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert 'File too large' in d['status'], d\n"
      "print(d['frames'], d['snapshots'])\n",
      {json});
  ASSERT_EQ(py.exit_code, 0) << py.err;
  long frames = 0, snapshots = 0;
  ASSERT_EQ(std::sscanf(py.out.c_str(), "%ld %ld", &frames, &snapshots), 2) << py.out;
  EXPECT_GE(frames, 10);
  EXPECT_GE(snapshots, 1);
  EXPECT_LE(std::filesystem::file_size(h5), 600000u);

  const auto repair = test::run_process({"/usr/bin/h5clear", "-s", "--increment", h5});
  ASSERT_EQ(repair.exit_code, 0) << repair.out << repair.err;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const size_t on_disk = test::read_all(file.openDataSet("/frames/time")).size();
  EXPECT_GE(on_disk, size_t(frames));
  EXPECT_LE(on_disk, size_t(frames) + 1);  // the failed frame's own time entry may have reached the disk
  for (const char* name : {"phi", "velocity", "stress", "surface"}) {
    const H5::DataSet ds = file.openDataSet(std::string("/frames/") + name);
    const std::vector<double> v = test::read_all(ds);
    const size_t per_frame = v.size() / test::dims(ds).at(0);
    ASSERT_GE(v.size(), size_t(frames) * per_frame) << name;
    for (size_t i = 0; i < size_t(frames) * per_frame; ++i) ASSERT_TRUE(std::isfinite(v[i])) << name << " frame " << i / per_frame;
  }
  EXPECT_GE(test::read_all(file.openDataSet("/particles/all/position/time")).size(), size_t(snapshots));
}

TEST(Cli, ASessionThatCannotBeMadeExits74) {
  // The file-size limit is met while the session file is being made (its
  // groups and empty series): exit 74 naming the cause, no crash.
  test::TempDir tmp;
  const std::string h5 = tmp.file("unmade.h5");
  const auto r = test::run_process({"/usr/bin/prlimit", "--fsize=3000", "--", GRANFLOW_BIN, "run", kColumn,
                                    "--duration", "0.1", "--out", h5});
  EXPECT_EQ(r.exit_code, 74) << r.err;
  EXPECT_NE(r.err.find("cannot create the session file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
}

TEST(Cli, ACheckpointThatCannotBeWrittenExits74AndLeavesNoFile) {
  // A checkpoint bigger than the file-size limit: the run stops with exit 74
  // naming the cause, not with a crash (its close failed, and HDF5 1.10
  // crashed retrying it), and neither the checkpoint nor its temporary is left.
  test::TempDir tmp;
  const std::string dir = tmp.file("ckpt");
  const std::string silo = GRANFLOW_SOURCE_DIR "/config/tests/silo_push_recycle_small.toml";  // coupled
  const auto r = test::run_process({"/usr/bin/prlimit", "--fsize=60000", "--", GRANFLOW_BIN, "run", silo,
                                    "--duration", "2", "--checkpoint-every", "1", "--checkpoint-dir", dir});
  EXPECT_EQ(r.exit_code, 74) << r.err;
  EXPECT_NE(r.err.find("cannot write the checkpoint"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  ASSERT_TRUE(std::filesystem::is_directory(dir));
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a partial checkpoint or its temporary was left";
}

TEST(Cli, TooLargeForcedStepIsReportedNotWrittenAsNaN) {
  // Verification 7 through the real binary: a forced step 1.5 times the
  // predicted limit (0.744 h / c_p with the default damping; h / c_p = 0.046
  // tau for this column) stops the run after frame 0 with exit 70 and a clear
  // message; nothing non-finite reaches the file.
  test::TempDir tmp;
  const std::string h5 = tmp.file("forced.h5");
  const auto r = granflow({"run", kColumn, "--duration", "5", "--set", "numerics.dt=0.052", "--out", h5});
  EXPECT_EQ(r.exit_code, 70) << r.err;
  EXPECT_NE(r.err.find("unstable time step"), std::string::npos) << r.err;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  ASSERT_EQ(time.size(), 1u);
  for (double v : test::read_all(file.openDataSet("/frames/velocity"))) ASSERT_TRUE(std::isfinite(v));
  for (double v : test::read_all(file.openDataSet("/frames/stress"))) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace granflow
