// granflowd's timing (issue 5, tests 6 and 7 on the daemon side): pacing,
// a clean SIGTERM within a second, the idle step at rest (CPU near zero, wakes
// on a command), and stale shared memory of a killed daemon removed at the
// next start. Serial (RUN_SERIAL), wide tolerances: the machine is shared.
// Real processes in a private network namespace (deploy/netns-launch).
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "integration/daemon_client.hh"
#include "support/dds_domains.hh"

using granflow::test::Clock;
using granflow::test::DaemonClient;
using granflow::test::start_daemon;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Sim tau per wall second between two Status samples of a running daemon.
double measured_rate(const granflow::Status& a, const granflow::Status& b) {
  return (b.sim_time() - a.sim_time()) / (b.wall_time() - a.wall_time());
}

/// Two Status samples `span` wall seconds apart (by the daemon's clock), the first after `settle` s.
std::pair<granflow::Status, granflow::Status> status_span(DaemonClient& client, double settle, double span) {
  auto first = client.wait_status(30, [&](const auto& s) { return s.wall_time() >= settle; });
  EXPECT_TRUE(first);
  if (!first) return {};
  auto second = client.wait_status(30, [&](const auto& s) { return s.wall_time() >= first->wall_time() + span; });
  EXPECT_TRUE(second);
  if (!second) return {};
  return {*first, *second};
}

}  // namespace

TEST(DaemonTiming, RealtimePaceTracksWallTimeAndMaxRunsFlatOut) {
  const int domain = granflow::test::dds_domain::daemon_pacing;
  // 1 cm beads: real time is sqrt(9.81 / 0.01) = 31.3 tau per s, which silo_small keeps up with.
  const double tau_per_s = std::sqrt(9.81 / 0.01);
  double realtime_rate = 0;
  {
    auto daemon = start_daemon(domain, "paced", "config/tests/silo_small.toml",
                               {"--pace", "realtime", "--bead-diameter", "0.01", "--status-hz", "2"});
    DaemonClient client(domain, "paced");
    ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
    auto [a, b] = status_span(client, 1.0, 3.0);
    realtime_rate = measured_rate(a, b);
    const double ratio = realtime_rate / tau_per_s;
    std::printf("[pacing] realtime: %.4g tau/s over %.3g s, sim/wall ratio %.4f (status rtf %.4f, health %s)\n",
                realtime_rate, b.wall_time() - a.wall_time(), ratio, b.real_time_factor(), b.health().c_str());
    EXPECT_NEAR(ratio, 1.0, 0.15);
    EXPECT_NEAR(b.real_time_factor(), 1.0, 0.2);
    EXPECT_EQ(b.requested_pace(), 1.0);
    EXPECT_EQ(b.health(), "ok") << b.health_message();
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
  }
  {
    auto daemon = start_daemon(domain, "unpaced", "config/tests/silo_small.toml",
                               {"--pace", "max", "--bead-diameter", "0.01", "--status-hz", "2"});
    DaemonClient client(domain, "unpaced");
    ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
    auto [a, b] = status_span(client, 1.0, 2.0);
    const double max_rate = measured_rate(a, b);
    std::printf("[pacing] max: %.4g tau/s (%.3g x real time at 1 cm beads, %.3g x the realtime run)\n", max_rate,
                max_rate / tau_per_s, max_rate / realtime_rate);
    EXPECT_GT(max_rate, 1.5 * realtime_rate) << "max should run well above real time on this small scene";
    EXPECT_EQ(b.requested_pace(), 0.0);
    EXPECT_EQ(b.health(), "ok");
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
  }
}

TEST(DaemonTiming, SigtermExitsZeroWithinOneSecond) {
  const int domain = granflow::test::dds_domain::daemon_signals;
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml", {"--pace", "max"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  ASSERT_TRUE(client.wait_status(20, [](const auto& s) { return s.continuum_steps() > 0; })) << daemon->err();
  const auto sent = Clock::now();
  daemon->signal(SIGTERM);
  const auto code = daemon->wait_for(5);
  const double took = seconds_since(sent);
  std::printf("[signals] SIGTERM to exit: %.3f s\n", took);
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM";
  EXPECT_EQ(*code, 0) << daemon->err();
  EXPECT_LT(took, 1.0);
  EXPECT_NE(daemon->err().find("stopped cleanly"), std::string::npos) << daemon->err();
}

TEST(DaemonTiming, IdleAtRestWithOrificeClosedAndWakesOnACommand) {
  const int domain = granflow::test::dds_domain::daemon_idle;
  // column_small: closed, at rest from t = 0.
  auto daemon = start_daemon(domain, "silo", "config/tests/column_small.toml", {"--pace", "realtime"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto idle = client.wait_status(30, [](const auto& s) { return s.health() == "idle"; });
  ASSERT_TRUE(idle) << daemon->err();
  EXPECT_NE(idle->health_message().find("orifice closed"), std::string::npos);

  const double cpu0 = daemon->cpu_seconds();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double cpu = (daemon->cpu_seconds() - cpu0) / seconds_since(t0);
  auto still = client.wait_status(5);
  ASSERT_TRUE(still);
  std::printf("[idle] CPU while idle: %.4f of one core (%.3g ms per s); steps %llu -> %llu\n", cpu, 1e3 * cpu,
              static_cast<unsigned long long>(idle->continuum_steps()),
              static_cast<unsigned long long>(still->continuum_steps()));
  EXPECT_LT(cpu, 0.05);
  EXPECT_EQ(still->health(), "idle");
  EXPECT_EQ(still->continuum_steps(), idle->continuum_steps()) << "an idle daemon does not step";

  auto ack = client.send(client.command(granflow::ORIFICE_OPEN));
  ASSERT_TRUE(ack && ack->accepted());
  auto woke = client.wait_status(10, [&](const auto& s) {
    return s.health() != "idle" && s.continuum_steps() > idle->continuum_steps();
  });
  ASSERT_TRUE(woke) << daemon->err();
  EXPECT_EQ(woke->health(), "ok") << woke->health_message();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(10), 0) << daemon->err();
}

namespace {

namespace fs = std::filesystem;

/// The Fast DDS segments `pid` owns: it holds their lock files /dev/shm/fastrtps_<16 chars>_el open (flock).
std::set<std::string> owned_segments(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(e.path(), ec).string();
    const std::string prefix = "/dev/shm/fastrtps_";
    if (target.starts_with(prefix) && target.ends_with("_el") && target.size() == prefix.size() + 16 + 3 &&
        target.find("port") == std::string::npos)
      out.insert(target.substr(9, target.size() - 9 - 3));  // fastrtps_<id>
  }
  return out;
}

}  // namespace

TEST(DaemonTiming, StaleSharedMemoryOfAKilledDaemonIsRemovedAtStart) {
  const int domain = granflow::test::dds_domain::daemon_shm;
  std::set<std::string> stale;
  {
    auto killed = start_daemon(domain, "silo", "config/tests/column_small.toml");
    DaemonClient client(domain, "silo");
    ASSERT_TRUE(client.wait_for_daemon()) << killed->err();
    stale = owned_segments(killed->pid());
    killed->signal(SIGKILL);
    ASSERT_EQ(killed->wait_for(5), 128 + SIGKILL);
  }
  ASSERT_FALSE(stale.empty()) << "the daemon should own a shared-memory segment";
  // Until the lock files are older than the cleanup's 2 s age guard (their age counts from the daemon's start),
  // not longer: any granflowd starting on this machine meanwhile would rightly remove them first.
  for (const std::string& s : stale) {
    std::error_code ec;
    while (fs::file_time_type::clock::now() - fs::last_write_time("/dev/shm/" + s + "_el", ec) <
           std::chrono::milliseconds(2100))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_FALSE(ec) << s << "_el vanished";
    ASSERT_TRUE(fs::exists("/dev/shm/" + s)) << s << ": a SIGKILLed daemon leaves it";
  }

  auto next = start_daemon(domain, "silo", "config/tests/column_small.toml");
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << next->err();
  for (const std::string& s : stale) {
    EXPECT_FALSE(fs::exists("/dev/shm/" + s)) << s << " left behind";
    EXPECT_FALSE(fs::exists("/dev/shm/" + s + "_el")) << s << "_el left behind";
  }
  EXPECT_NE(next->err().find("stale shared-memory segments"), std::string::npos) << next->err();
  std::printf("[shm] %zu stale segment(s) of the killed daemon removed at the next start\n", stale.size());
  next->signal(SIGTERM);
  EXPECT_EQ(next->wait_for(10), 0) << next->err();
}
