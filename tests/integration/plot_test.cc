// `granflow plot` through the real binary: a short coupled session (the DEM
// reference silo, 2 tau) plotted for every field, alone and beside the DEM
// window; each PNG is read back with cairo and must have the asked size and not
// be uniform (the panel holds more than a few colours). Bad field names and
// frames or times out of range exit 64 / 65 with a message.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "integration/run_binaries.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kW40 = GRANFLOW_SOURCE_DIR "/config/silo_w40.toml";
const std::string kDem = GRANFLOW_SOURCE_DIR "/config/reference/dem/fields_W40_D6.txt";
const std::vector<std::string> kFields = {"phi", "speed", "pressure", "shear_rate", "principal_stress"};

using test::granflow;

/// A PNG read back: its size and how many distinct colours it has.
struct Png {
  int width = 0, height = 0;
  size_t colours = 0;
};

Png read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Png p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    p.width = cairo_image_surface_get_width(s);
    p.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    std::set<std::uint32_t> seen;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        seen.insert(reinterpret_cast<const std::uint32_t*>(data + size_t(y) * stride)[x] & 0xffffff);
    p.colours = seen.size();
  }
  cairo_surface_destroy(s);
  return p;
}

class Plot : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    session_ = tmp_->file("w40.h5");
    const auto r = granflow({"run", kW40, "--duration", "2", "--frame-every", "0.1", "--quiet", "--out", session_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static test::TempDir* tmp_;
  static std::string session_;
};
test::TempDir* Plot::tmp_ = nullptr;
std::string Plot::session_;

TEST_F(Plot, EveryFieldAloneAndBesideTheDem) {
  for (const std::string& field : kFields) {
    SCOPED_TRACE(field);
    const std::string alone = tmp_->file(field + ".png"), beside = tmp_->file(field + "_dem.png");
    auto r = granflow({"plot", session_, "--field", field, "--time", "2", "--size", "640x480", "-o", alone});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Png p = read_png(alone);
    EXPECT_EQ(p.width, 640);
    EXPECT_EQ(p.height, 480);
    // Not uniform: the colour map (or the segments over the material) makes many colours.
    EXPECT_GT(p.colours, 20u);

    r = granflow({"plot", session_, "--field", field, "--frame", "20", "--dem", kDem, "-o", beside});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    p = read_png(beside);
    // The default size: 600 px tall, wide enough for the two panels (logged).
    EXPECT_EQ(p.height, 600);
    EXPECT_NE(r.err.find("(" + std::to_string(p.width) + "x600 px)"), std::string::npos) << r.err;
    EXPECT_GT(p.width, 800);
    EXPECT_GT(p.colours, 20u);
    EXPECT_NE(r.err.find("frame 20"), std::string::npos) << r.err;
  }
}

TEST_F(Plot, ColourRangeOptionIsUsed) {
  const std::string out = tmp_->file("phi_range.png");
  const auto r = granflow({"plot", session_, "--field", "phi", "--min", "0.3", "--max", "0.7", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("range 0.3 .. 0.7"), std::string::npos) << r.err;
}

TEST_F(Plot, BadRequestsExitWithAMessage) {
  struct Bad {
    std::vector<std::string> args;
    int code;
    std::string message;
  };
  const std::string out = tmp_->file("bad.png");
  const std::vector<Bad> bad = {
      {{"--field", "density"}, 64, "unknown field"},
      {{"--field", "phi", "--frame", "21"}, 65, "out of range"},  // frames 0 .. 20
      {{"--field", "phi", "--frame", "-1"}, 65, "out of range"},
      {{"--field", "phi", "--time", "7"}, 65, "out of range"},
      {{"--field", "phi", "--time", "1", "--frame", "3"}, 64, "excludes"},
      {{"--field", "phi", "--size", "10x10"}, 64, "--size"},
      {{"--field", "phi", "--min", "1", "--max", "0"}, 64, "range is empty"},
  };
  for (const Bad& b : bad) {
    std::vector<std::string> args{"plot", session_};
    args.insert(args.end(), b.args.begin(), b.args.end());
    args.insert(args.end(), {"-o", out});
    const auto r = granflow(args);
    std::string cmd;
    for (const auto& a : b.args) cmd += a + " ";
    EXPECT_EQ(r.exit_code, b.code) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << cmd << "\n" << r.err;
  }
  // Not a session file: 65.
  const std::string text = tmp_->write("not.h5", "hello\n");
  const auto r = granflow({"plot", text, "--field", "phi", "-o", out});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  // An unwritable output: 74.
  const auto w = granflow({"plot", session_, "--field", "phi", "-o", "/nonexistent/dir/x.png"});
  EXPECT_EQ(w.exit_code, 74) << w.err;
  EXPECT_NE(w.err.find("cannot write"), std::string::npos) << w.err;
}

}  // namespace
}  // namespace granflow
