// Stability suite 3 (issue 4): extreme but valid inputs through the real
// binary, each under a timeout. Every one must either run to the end with a
// finite, sensible session (every frame value finite, phi in [0, 0.74], the
// particle count balanced) or stop with the project's exit code and a message
// that says why; never a crash, a hang or a silent NaN. The table of inputs
// and outcomes is in docs/stability.md.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "integration/run_binaries.hh"
#include "support/h5_read.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

const std::string kSilo = GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml";

/// One hostile input: the --set overrides on silo_small (30 d wide, 20 d fill,
/// 6 d slot open) with particles on, what must happen, and the check of a run.
struct Hostile {
  std::string name;
  std::vector<std::string> sets;
  double duration;
  int exit_code;           ///< expected
  std::string message;     ///< expected in stderr when exit_code != 0
};

/// granflow run under `timeout` (exit 124 if it hangs; KILL 10 s later if TERM did not stop it).
test::ProcessResult run_with_timeout(const std::vector<std::string>& args, int seconds) {
  std::vector<std::string> argv{"/usr/bin/timeout", "-k", "10", std::to_string(seconds), GRANFLOW_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv);
}

/// Every frame value finite, phi in [0, 0.74], particles_in + discharged constant.
void expect_sane_session(const std::string& h5) {
  H5::H5File file(h5, H5F_ACC_RDONLY);
  for (const char* name : {"/frames/phi", "/frames/velocity", "/frames/stress", "/frames/surface"}) {
    const std::vector<double> v = test::read_all(file.openDataSet(name));
    size_t bad = 0;
    for (double x : v) bad += !std::isfinite(x);
    EXPECT_EQ(bad, 0u) << name;
  }
  for (double phi : test::read_all(file.openDataSet("/frames/phi"))) {
    ASSERT_GE(phi, 0.0);
    ASSERT_LE(phi, 0.74 + 1e-6);
  }
  if (file.nameExists("/frames/particles_in")) {
    const std::vector<double> in = test::read_all(file.openDataSet("/frames/particles_in"));
    const std::vector<double> out = test::read_all(file.openDataSet("/frames/discharged"));
    for (size_t f = 0; f < in.size(); ++f) EXPECT_EQ(in[f] + out[f], in[0] + out[0]) << "frame " << f;
  }
}

std::vector<double> series(const std::string& h5, const std::string& name) {
  H5::H5File file(h5, H5F_ACC_RDONLY);
  return test::read_all(file.openDataSet(name));
}

TEST(HostileInputs, RunCorrectlyOrStopWithAClearMessage) {
  test::TempDir tmp;
  const std::string one_over_slot = tmp.write("one_over_slot.txt", "# x y z diameter\n15 2 0.5 1\n");
  const std::string one_aside = tmp.write("one_aside.txt", "5 2 0.5 1\n");
  const std::string none = tmp.write("none.txt", "# no particles\n");
  const std::vector<std::string> coupled{"--set", "discrete.enabled=true", "--set", "container.depth=4"};
  const std::vector<Hostile> cases = {
      {"very soft (K 100, G 50)", {"material.bulk_modulus=100", "material.shear_modulus=50"}, 5, 0, ""},
      {"too soft (K 20, G 10)", {"material.bulk_modulus=20", "material.shear_modulus=10"}, 5, 70, "too soft"},
      {"far too soft (K 1, G 0.5)", {"material.bulk_modulus=1", "material.shear_modulus=0.5"}, 5, 70, "too soft"},
      {"cfl above the limit", {"numerics.cfl=0.9"}, 1, 78, "exceeds the stability limit"},
      {"tiny shear modulus (G 1e-3)", {"material.shear_modulus=0.001", "numerics.relax_max_steps=20000"}, 5, 70,
       "initial equilibrium not reached"},
      {"very stiff (K 2e7, G 1e7)", {"material.bulk_modulus=2e7", "material.shear_modulus=1e7"}, 1, 0, ""},
      {"extremely stiff (K 2e9, G 1e9)", {"material.bulk_modulus=2e9", "material.shear_modulus=1e9"}, 0.02, 0, ""},
      {"frictionless walls and base", {"walls.mu=0", "walls.base_mu=0"}, 5, 0, ""},
      {"orifice the full base width", {"orifice.width=30"}, 5, 0, ""},
      {"zero gravity", {"physics.gravity=0"}, 3, 0, ""},
      {"single particle over the slot", {"packing.source=\"" + one_over_slot + "\""}, 3, 0, ""},
      {"single particle beside the slot", {"packing.source=\"" + one_aside + "\""}, 3, 0, ""},
      {"packing file without particles", {"packing.source=\"" + none + "\""}, 3, 65, "no particles"},
      {"fill below one diameter", {"material.fill_height=0.3"}, 3, 78, "fill_height must be >= diameter_max"},
      {"zero fill", {"material.fill_height=0"}, 3, 78, "must be > 0"},
  };
  for (size_t n = 0; n < cases.size(); ++n) {
    const Hostile& c = cases[n];
    SCOPED_TRACE(c.name);
    const std::string h5 = tmp.file("case" + std::to_string(n) + ".h5");
    std::vector<std::string> args{"run", kSilo, "--duration", std::to_string(c.duration), "--frame-every", "0.5",
                                  "--quiet", "--out", h5};
    args.insert(args.end(), coupled.begin(), coupled.end());
    for (const std::string& s : c.sets) args.insert(args.end(), {"--set", s});
    const auto r = run_with_timeout(args, 90);
    std::printf("%-34s exit %d  %s\n", c.name.c_str(), r.exit_code,
                r.err.empty() ? "" : r.err.substr(0, r.err.find('\n')).substr(0, 150).c_str());
    ASSERT_NE(r.exit_code, 124) << "timed out (a hang)";
    ASSERT_LT(r.exit_code, 128) << "killed by a signal (a crash or the timeout)\n" << r.err;
    ASSERT_EQ(r.exit_code, c.exit_code) << r.err;
    if (c.exit_code != 0) {
      EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
      continue;
    }
    expect_sane_session(h5);
    const std::vector<double> time = series(h5, "/frames/time");
    ASSERT_FALSE(time.empty());
    EXPECT_NEAR(time.back(), c.duration, 1e-6);
  }
}

TEST(HostileInputs, OutcomesAreSensible) {
  // The runs above say "finite"; these say "right": the full-width slot empties
  // most of the silo, zero gravity moves nothing, a lone particle over the slot
  // falls out and one beside it stays.
  test::TempDir tmp;
  const std::vector<std::string> base{"run", kSilo, "--duration", "5", "--frame-every", "0.5", "--quiet",
                                      "--set", "discrete.enabled=true", "--set", "container.depth=4"};
  auto run = [&](const std::string& name, std::vector<std::string> sets, double duration) {
    std::vector<std::string> args = base;
    args[3] = std::to_string(duration);
    for (auto& s : sets) args.insert(args.end(), {"--set", s});
    const std::string h5 = tmp.file(name + ".h5");
    args.insert(args.end(), {"--out", h5});
    const auto r = run_with_timeout(args, 90);
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    return h5;
  };
  const std::string full = run("full", {"orifice.width=30"}, 5);
  const std::vector<double> in = series(full, "/frames/particles_in"), out = series(full, "/frames/discharged");
  EXPECT_GT(out.back(), 0.5 * in.front()) << "a full-width slot drained " << out.back() << " of " << in.front();

  const std::string still = run("still", {"physics.gravity=0"}, 3);
  EXPECT_EQ(series(still, "/frames/discharged").back(), 0);
  double fastest = 0;
  for (double v : series(still, "/frames/velocity")) fastest = std::max(fastest, std::abs(v));
  EXPECT_LT(fastest, 1e-6);

  const std::string over = run("over", {"packing.source=\"" + tmp.write("a.txt", "15 2 0.5 1\n") + "\""}, 3);
  EXPECT_EQ(series(over, "/frames/discharged").back(), 1);
  const std::string aside = run("aside", {"packing.source=\"" + tmp.write("b.txt", "5 2 0.5 1\n") + "\""}, 3);
  EXPECT_EQ(series(aside, "/frames/particles_in").back(), 1);
}

}  // namespace
}  // namespace granflow
