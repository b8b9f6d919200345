// granctl against the real granflowd (issue 5, tests 1, 2, 3, 8 and the
// killed-client half of 7, from the operator's side): both are child
// processes of this test binary, which runs in a private network namespace
// (deploy/netns-launch); one DDS domain per case. Scenes: config/tests/
// silo_small (30 x 25 d, draining through a 6 d slot) run coupled, and
// column_small (the continuum alone, closed, at rest) with a pushed plate on
// the right of its base.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "granctl_processes.hh"
#include "support/child_process.hh"
#include "support/dds_domains.hh"

using granflow::test::ChildProcess;
using granflow::test::granctl;
using granflow::test::granctl_args;
namespace domain = granflow::test::dds_domain;

namespace {

/// column_small with a plate over x = 7 .. 10 d that may rise to 2 d.
const std::vector<std::string> kPlate{"--set", "push.x_min=7", "--set", "push.x_max=10", "--set", "push.z_max=2"};

std::unique_ptr<ChildProcess> start_daemon(int dds_domain, const std::string& scene,
                                           const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{GRANFLOWD_BIN, "--scene", std::string(GRANFLOW_SOURCE_DIR) + "/" + scene,
                                "--unit", "silo", "--domain", std::to_string(dds_domain), "--status-hz", "4"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(argv);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// One FieldFrame as granctl watch --json printed it, read back by Python's json module.
struct WatchedFrame {
  double sim_time = 0;
  std::size_t nx = 0, nz = 0;
  std::vector<double> slice;  ///< [nz][nx], NaN = empty
  double at(std::size_t i, std::size_t k) const { return slice[k * nx + i]; }
  double sum() const {
    double s = 0;
    for (const double v : slice) s += std::isnan(v) ? 0 : v;
    return s;
  }
};

std::optional<WatchedFrame> watch_frame(int dds_domain, const std::string& field) {
  const auto r = granctl(granctl_args("silo", dds_domain, 20, {"--json", "watch", "--field", field, "--frames", "1"}));
  if (r.result.exit_code != 0) {
    ADD_FAILURE() << "granctl watch exit " << r.result.exit_code << ": " << r.result.err;
    return std::nullopt;
  }
  granflow::test::TempDir tmp;
  const auto parsed = granflow::test::run_process({PYTHON3, "-c", R"(
import json, sys
f = json.loads(open(sys.argv[1]).readline())
print(f["sim_time"], f["nx"], f["nz"])
print(" ".join("nan" if v is None else repr(v) for row in f["slice"] for v in row))
)", tmp.write("frame.json", r.result.out)});
  if (parsed.exit_code != 0) {
    ADD_FAILURE() << parsed.err;
    return std::nullopt;
  }
  std::istringstream in(parsed.out);
  WatchedFrame f;
  in >> f.sim_time >> f.nx >> f.nz;
  std::string v;
  while (in >> v) f.slice.push_back(v == "nan" ? NAN : std::stod(v));
  if (f.slice.size() != f.nx * f.nz) {
    ADD_FAILURE() << "slice of " << f.slice.size() << " values for " << f.nx << " x " << f.nz;
    return std::nullopt;
  }
  return f;
}

/// granctl --json state, the value of `key` as printed ("" if absent).
std::string state_value(const std::string& state_json, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const auto at = state_json.find(tag);
  if (at == std::string::npos) return "";
  const auto start = at + tag.size();
  return state_json.substr(start, state_json.find_first_of(",}", start) - start);
}

std::string state_json(int dds_domain) {
  const auto r = granctl(granctl_args("silo", dds_domain, 20, {"--json", "state"}));
  EXPECT_EQ(r.result.exit_code, 0) << r.result.err;
  return r.result.out;
}

/// Waits (up to 60 s: startup relaxes the scene first) until granctl gets the daemon's state.
bool wait_until_serving(int dds_domain, ChildProcess& daemon) {
  const auto r = granctl(granctl_args("silo", dds_domain, 60, {"state"}));
  if (r.result.exit_code != 0) ADD_FAILURE() << r.result.err << "\ndaemon:\n" << daemon.err();
  return r.result.exit_code == 0;
}

/// Particles discharged so far, from granctl --json status (-1 if it failed).
long discharged(int dds_domain) {
  const auto r = granctl(granctl_args("silo", dds_domain, 20, {"--json", "status"}));
  EXPECT_EQ(r.result.exit_code, 0) << r.result.err;
  const std::string value = state_value(r.result.out, "discharged");
  return value.empty() ? -1 : std::stol(value);
}

void stop(ChildProcess& daemon) {
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait_for(10), 0) << daemon.err();
}

}  // namespace

TEST(GranctlDaemon, OrificeCloseStopsDischargeAndOpenRestartsIt) {
  const int d = domain::granctl_daemon_orifice;
  // silo_small coupled (particles, so Status counts the discharged ones; 3.5 d deep for the packing
  // generator), its packing generated into a fresh cache; 0.02 x real time for 1 mm beads (~2 tau per wall
  // second), so the 6 d slot drains ~25 particles per tau of its ~2300.
  granflow::test::TempDir cache;
  setenv("GRANFLOW_CACHE", cache.path().c_str(), 1);
  auto daemon = start_daemon(d, "config/tests/silo_small.toml",
                             {"--set", "discrete.enabled=true", "--set", "container.depth=3.5", "--pace", "0.02"});
  ASSERT_TRUE(wait_until_serving(d, *daemon));
  EXPECT_EQ(state_value(state_json(d), "orifice_open"), "true") << "silo_small drains from t = 0";

  const auto open0 = discharged(d);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto open1 = discharged(d);
  std::printf("[orifice] open:     discharged %ld -> %ld\n", open0, open1);
  EXPECT_GT(open1, open0 + 5) << "draining while open";

  const auto close = granctl(granctl_args("silo", d, 10, {"orifice", "close"}));
  ASSERT_EQ(close.result.exit_code, 0) << close.result.out << close.result.err;
  EXPECT_TRUE(contains(close.result.out, "accepted: orifice close")) << close.result.out;
  const auto state = granctl(granctl_args("silo", d, 10, {"state"}));
  EXPECT_TRUE(contains(state.result.out, "closed")) << state.result.out;

  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // Status comes at 4 Hz
  const auto closed0 = discharged(d);
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  const auto closed1 = discharged(d);
  std::printf("[orifice] closed:   discharged %ld -> %ld\n", closed0, closed1);
  EXPECT_EQ(closed1, closed0) << "no discharge while closed";

  const auto open = granctl(granctl_args("silo", d, 10, {"--json", "orifice", "open"}));
  ASSERT_EQ(open.result.exit_code, 0) << open.result.out << open.result.err;
  EXPECT_EQ(state_value(state_json(d), "orifice_open"), "true");
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  const auto reopened = discharged(d);
  std::printf("[orifice] reopened: discharged %ld -> %ld\n", closed1, reopened);
  EXPECT_GT(reopened, closed1 + 5) << "draining again after orifice open";
  stop(*daemon);
}

TEST(GranctlDaemon, PushMovesThePlateAndTheMaterialOnIt) {
  const int d = domain::granctl_daemon_push;
  auto daemon = start_daemon(d, "config/tests/column_small.toml", [] {
    auto extra = kPlate;
    extra.insert(extra.end(), {"--pace", "0.05"});
    return extra;
  }());
  ASSERT_TRUE(wait_until_serving(d, *daemon));
  const std::string before = state_json(d);
  EXPECT_EQ(state_value(before, "has_plate"), "true") << before;
  EXPECT_EQ(state_value(before, "plate_height"), "0") << before;

  const auto rest = watch_frame(d, "speed");
  ASSERT_TRUE(rest);
  const std::size_t plate_column = rest->nx - 1;  // the right-most cells, over the plate (x = 7 .. 10 d)
  ASSERT_GT(rest->nz, 3u);
  EXPECT_LT(rest->at(plate_column, 1), 0.01) << "column at rest before the push";

  const auto push = granctl(granctl_args("silo", d, 10, {"--json", "push", "--speed", "0.05"}));
  ASSERT_EQ(push.result.exit_code, 0) << push.result.out << push.result.err;
  EXPECT_TRUE(contains(push.result.out, "\"result\": \"accepted\"")) << push.result.out;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));

  const auto pushed = watch_frame(d, "speed");
  ASSERT_TRUE(pushed);
  std::printf("[push] speed over the plate at t = %.3f tau, rows 1..3: %.4f %.4f %.4f\n", pushed->sim_time,
              pushed->at(plate_column, 1), pushed->at(plate_column, 2), pushed->at(plate_column, 3));
  EXPECT_GT(pushed->at(plate_column, 1), 0.02) << "the material on the plate moves with it (0.05 sqrt(g d))";
  EXPECT_LT(pushed->at(plate_column, 1), 0.1);
  const std::string rising = state_json(d);
  EXPECT_EQ(state_value(rising, "push_speed"), "0.05") << rising;
  const double height = std::stod(state_value(rising, "plate_height"));
  EXPECT_GT(height, 0.0) << rising;

  ASSERT_EQ(granctl(granctl_args("silo", d, 10, {"push", "--speed", "0"})).result.exit_code, 0);
  const double stopped_at = std::stod(state_value(state_json(d), "plate_height"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const std::string stopped = state_json(d);
  EXPECT_EQ(state_value(stopped, "push_speed"), "0");
  EXPECT_DOUBLE_EQ(std::stod(state_value(stopped, "plate_height")), stopped_at) << "speed 0 holds the plate";
  stop(*daemon);
}

TEST(GranctlDaemon, InvalidCommandsAreRejectedWithReasonsAndChangeNothing) {
  const int d = domain::granctl_daemon_invalid;
  auto daemon = start_daemon(d, "config/tests/column_small.toml", kPlate);
  ASSERT_TRUE(wait_until_serving(d, *daemon));
  const std::string before = state_json(d);

  struct Case {
    std::vector<std::string> args;
    std::string reason_has;
  };
  const std::vector<Case> cases{
      {{"push", "--speed", "nan"}, "not a finite number"},
      {{"push", "--speed", "1e9"}, "outside"},
      {{"push", "--speed", "-0.1"}, "outside [0, 2] d"},  // the plate is at the base
      {{"orifice", "open", "--width", "40"}, "does not fit"},
      {{"orifice", "open", "--width", "-3"}, "finite number >= 0"},
  };
  std::string last_reason;
  for (const Case& c : cases) {
    const auto r = granctl(granctl_args("silo", d, 10, c.args));
    EXPECT_EQ(r.result.exit_code, 1) << c.args[0] << " " << c.args.back() << ": " << r.result.out << r.result.err;
    EXPECT_TRUE(contains(r.result.out, "rejected: ")) << r.result.out;
    EXPECT_TRUE(contains(r.result.out, c.reason_has)) << r.result.out;
    last_reason = r.result.out.substr(r.result.out.rfind(": ") + 2);
    last_reason.pop_back();  // the newline
  }
  const std::string after = state_json(d);
  for (const char* key : {"orifice_open", "orifice_width", "push_speed", "plate_height", "paused",
                          "last_accepted_seq"})
    EXPECT_EQ(state_value(after, key), state_value(before, key)) << key << ": a rejection changes nothing";
  EXPECT_TRUE(contains(after, "\"last_rejected_reason\": \"" + last_reason + "\"")) << last_reason << "\n" << after;

  // Another unit: no daemon of that unit answers (its topics have no reader), so 69, and silo's state is untouched.
  const auto other = granctl(granctl_args("other", d, 1.5, {"orifice", "open"}));
  EXPECT_EQ(other.result.exit_code, 69) << other.result.err;
  EXPECT_TRUE(contains(other.result.err, "no daemon of unit 'other'")) << other.result.err;
  EXPECT_EQ(state_value(state_json(d), "orifice_open"), "false");
  stop(*daemon);
}

TEST(GranctlDaemon, TwoGranctlsAtOnceEachGetTheirOwnAck) {
  const int d = domain::granctl_daemon_concurrent;
  auto daemon = start_daemon(d, "config/tests/column_small.toml", kPlate);
  ASSERT_TRUE(wait_until_serving(d, *daemon));
  granflow::test::TimedResult a, b;
  std::thread first([&] { a = granctl(granctl_args("silo", d, 10, {"--json", "orifice", "open"})); });
  std::thread second([&] { b = granctl(granctl_args("silo", d, 10, {"--json", "push", "--speed", "0.02"})); });
  first.join();
  second.join();
  ASSERT_EQ(a.result.exit_code, 0) << a.result.out << a.result.err;
  ASSERT_EQ(b.result.exit_code, 0) << b.result.out << b.result.err;
  EXPECT_TRUE(contains(a.result.out, "\"kind\": \"orifice_open\"")) << a.result.out;
  EXPECT_TRUE(contains(b.result.out, "\"kind\": \"set_push_speed\"")) << b.result.out;
  EXPECT_NE(state_value(a.result.out, "source"), state_value(b.result.out, "source"));
  const std::string after = state_json(d);
  EXPECT_EQ(state_value(after, "orifice_open"), "true") << after;
  EXPECT_EQ(state_value(after, "push_speed"), "0.02") << after;
  stop(*daemon);
}

TEST(GranctlDaemon, KilledGranctlsNeverHarmTheDaemon) {
  const int d = domain::granctl_daemon_killed;
  auto daemon = start_daemon(d, "config/tests/column_small.toml", kPlate);
  ASSERT_TRUE(wait_until_serving(d, *daemon));
  // SIGKILL at several points of a granctl's life: starting, discovering, waiting for or reading its ack.
  for (const int ms : {50, 150, 300, 450, 600, 900}) {
    ChildProcess victim({GRANCTL_BIN, "--unit", "silo", "--domain", std::to_string(d), "--timeout", "10", "pause"});
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    victim.signal(SIGKILL);
    victim.wait_for(5);
  }
  ASSERT_TRUE(daemon->running()) << daemon->err();
  const auto next = granctl(granctl_args("silo", d, 10, {"--json", "resume"}));
  EXPECT_EQ(next.result.exit_code, 0) << next.result.out << next.result.err << "\ndaemon:\n" << daemon->err();
  EXPECT_LT(next.seconds, 5.0);
  const auto status = granctl(granctl_args("silo", d, 10, {"status"}));
  EXPECT_EQ(status.result.exit_code, 0) << status.result.err;
  stop(*daemon);
}
