// Summary JSON: escaping, and that the object is valid JSON with the keys the
// issue names (checked by Python's json module, independent of our writer).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli/summary_json.hh"
#include "model/errors.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

TEST(SummaryJson, StringEscaping) {
  EXPECT_EQ(json_string("plain"), "\"plain\"");
  EXPECT_EQ(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_string("l1\nl2\t\r"), "\"l1\\nl2\\t\\r\"");
  EXPECT_EQ(json_string(std::string("\x01", 1)), "\"\\u0001\"");
  EXPECT_EQ(json_string("ü"), "\"ü\"");
}

TEST(SummaryJson, Numbers) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(2), "2");
  EXPECT_EQ(json_number(NAN), "null");
  EXPECT_EQ(json_number(INFINITY), "null");
}

TEST(SummaryJson, ValidJsonWithTheKeys) {
  RunSummary s;
  s.scene = "col";
  s.status = "step 12, t = 0.3: non-finite \"stress\"\nat cell (1, 0, 2)\\";
  s.sim_time = 0.3;
  s.wall_seconds = 1.5;
  s.continuum_steps = 12;
  s.dt = 0.025;
  s.relax_steps = 4000;
  s.relax_residual = 9e-5;
  s.relax_converged = true;
  s.frames = 4;
  s.phases = {{"momentum", 0.5}, {"stress", 0.25}};

  test::TempDir tmp;
  const std::string path = tmp.file("s.json");
  write_summary_json(path, s);
  const std::string check =
      "import json, sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert d['status'] == sys.argv[2], d['status']\n"
      "assert d['sim_time'] == 0.3 and d['wall_seconds'] == 1.5 and d['continuum_steps'] == 12\n"
      "assert d['dt'] == 0.025 and d['relax_steps'] == 4000 and d['relax_residual'] == 9e-5\n"
      "assert d['phases'] == {'momentum': 0.5, 'stress': 0.25}, d['phases']\n"
      "assert d['out'] is None and d['discharged_mass'] is None and d['frames'] == 4\n";
  const auto r = test::run_process({PYTHON3, "-c", check, path, s.status});
  EXPECT_EQ(r.exit_code, 0) << r.err << "\n" << test::read_text(path);
}

TEST(SummaryJson, EmptyPhasesAndUnknownValues) {
  RunSummary s;
  const std::string j = summary_to_json(s);
  EXPECT_NE(j.find("\"phases\": {}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"dt\": null"), std::string::npos) << j;
}

TEST(SummaryJson, UnwritablePathIsAnOutputError) {
  EXPECT_THROW(write_summary_json("/nonexistent-dir/s.json", RunSummary{}), OutputError);
}

}  // namespace
}  // namespace granflow
