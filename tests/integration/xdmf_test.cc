// The XDMF sidecar through the real binaries: `granflow run --out` writes it when
// the run ends (also when it stops on a numerical failure), `granflow xdmf`
// writes it for any session, and ParaView's own XDMF readers (pvpython, Debian's
// paraview) load it with the values of the session's datasets
// (xdmf_reader_check.py, which reads the session with h5py). Bad inputs exit 65,
// an unwritable output 74; the session file is never changed and no temporary
// file is left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "integration/run_binaries.hh"
#include "support/h5_read.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const std::string kW40 = GRANFLOW_SOURCE_DIR "/config/silo_w40.toml";
const std::string kColumn = GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml";
const std::string kReaderCheck = GRANFLOW_SOURCE_DIR "/tests/integration/xdmf_reader_check.py";

using test::granflow;

/// Loads `xdmf` in ParaView's readers and checks it against `h5`; the result of pvpython.
test::ProcessResult paraview_check(const std::string& xdmf, const std::string& h5) {
  return test::run_process({PVPYTHON, "--force-offscreen-rendering", kReaderCheck, xdmf, h5});
}

/// How many frame grids an XDMF file lists.
size_t frame_grids(const std::string& xdmf) {
  const std::string text = test::read_text(xdmf);
  size_t n = 0;
  for (size_t at = text.find("<Grid Name=\"frame "); at != std::string::npos; at = text.find("<Grid Name=\"frame ", at + 1))
    ++n;
  return n;
}

class Xdmf : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    session_ = tmp_->file("w40.h5");
    // Coupled, with particles; snapshot times (0, 0.4, 0.8, 1) not all frame times;
    // two y layers, so the grid is 16 x 2 x 20 cells (a 3-D cell order to get right).
    const auto r = granflow({"run", kW40, "--duration", "1", "--frame-every", "0.25", "--particles-every", "0.4",
                             "--set", "grid.y_layers=2", "--quiet", "--out", session_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static test::TempDir* tmp_;
  static std::string session_;
};
test::TempDir* Xdmf::tmp_ = nullptr;
std::string Xdmf::session_;

TEST_F(Xdmf, RunWritesTheSidecarAndParaViewReadsIt) {
  ASSERT_STRNE(PVPYTHON, "") << "pvpython not found at configure time: install paraview and python3-paraview "
                                "(deploy/install-deps.sh), then re-run cmake";
  const std::string xdmf = tmp_->file("w40.xdmf");
  ASSERT_TRUE(fs::exists(xdmf));
  ASSERT_TRUE(fs::exists(xdmf + ".h5"));
  EXPECT_EQ(frame_grids(xdmf), 5u);  // t = 0, 0.25, 0.5, 0.75, 1
  EXPECT_TRUE(test::temporary_files(tmp_->path()).empty());
  const auto r = paraview_check(xdmf, session_);
  std::cout << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("OK"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("XDMF Reader: 7 time steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Xdmf3 Reader S: 7 time steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Xdmf3 Reader T: 7 time steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dims (17, 3, 21)"), std::string::npos) << r.out;
}

TEST_F(Xdmf, CommandWritesElsewhereWithoutTouchingTheSession) {
  const std::string before = test::read_text(session_);
  ASSERT_FALSE(before.empty());
  fs::create_directories(tmp_->file("elsewhere/deeper"));
  const std::string xdmf = tmp_->file("elsewhere/deeper/view.xdmf");
  const auto r = granflow({"xdmf", session_, "-o", xdmf});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("5 frames, 4 particle snapshots"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_text(session_), before);  // byte for byte
  EXPECT_TRUE(fs::exists(xdmf + ".h5"));
  EXPECT_TRUE(test::temporary_files(tmp_->file("elsewhere/deeper")).empty());
  // The companion names the session by a relative path: the reader must find it from there.
  const auto check = paraview_check(xdmf, session_);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;

  // Written again over the first: replaced whole.
  const auto again = granflow({"xdmf", session_, "-o", xdmf});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(frame_grids(xdmf), 5u);
}

TEST_F(Xdmf, BadSessionsExit65AndUnwritableOutputs74) {
  // Not HDF5.
  const std::string text = tmp_->write("notes.h5", "not an HDF5 file\n");
  auto r = granflow({"xdmf", text, "-o", tmp_->file("notes.xdmf")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  // Truncated: the first 64 kB of the session.
  const std::string whole = test::read_text(session_);
  const std::string cut = tmp_->write("cut.h5", whole.substr(0, 65536));
  r = granflow({"xdmf", cut, "-o", tmp_->file("cut.xdmf")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("cut.h5"), std::string::npos) << r.err;
  // HDF5 but not a session (the sidecar's own companion).
  ASSERT_EQ(granflow({"xdmf", session_, "-o", tmp_->file("c.xdmf")}).exit_code, 0);
  r = granflow({"xdmf", tmp_->file("c.xdmf.h5"), "-o", tmp_->file("cc.xdmf")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("not a granflow session"), std::string::npos) << r.err;
  // Missing file.
  r = granflow({"xdmf", tmp_->file("absent.h5")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  // Output under a regular file (no such directory).
  r = granflow({"xdmf", session_, "-o", text + "/x.xdmf"});
  EXPECT_EQ(r.exit_code, 74) << r.err;
  // Output onto the session itself.
  r = granflow({"xdmf", session_, "-o", session_});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_EQ(test::read_text(session_), whole);
  for (const char* left : {"notes.xdmf", "cut.xdmf", "cc.xdmf"}) EXPECT_FALSE(fs::exists(tmp_->file(left))) << left;
  EXPECT_TRUE(test::temporary_files(tmp_->path()).empty());
  r = granflow({"xdmf", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("ParaView"), std::string::npos) << r.out;
}

TEST(XdmfRun, NumericalFailureStopStillWritesTheSidecar) {
  // As Cli.InstabilityKeepsTheFramesWritten: the plate outruns the wave speed and
  // the run stops with exit 70 after a few frames; the sidecar lists exactly those.
  test::TempDir tmp;
  const std::string h5 = tmp.file("unstable.h5");
  const auto r = granflow({"run", kColumn, "--duration", "5", "--set", "push.x_max=10", "--set", "push.speed=100",
                           "--out", h5, "--quiet"});
  ASSERT_EQ(r.exit_code, 70) << r.err;
  const std::string xdmf = tmp.file("unstable.xdmf");
  ASSERT_TRUE(fs::exists(xdmf)) << r.err;
  const size_t frames = test::read_all(H5::H5File(h5, H5F_ACC_RDONLY).openDataSet("/frames/time")).size();
  EXPECT_GE(frames, 1u);
  EXPECT_EQ(frame_grids(xdmf), frames);
}

}  // namespace
}  // namespace granflow
