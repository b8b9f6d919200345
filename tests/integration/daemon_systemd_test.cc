// granflowd under systemd (issue 13, part 2): the unit file passes
// `systemd-analyze verify`; under a real NOTIFY_SOCKET (a datagram socket
// this test binds, as systemd does) the daemon sends READY=1, then WATCHDOG=1
// at least every WatchdogSec/2, stops pinging while its loop is stalled (the
// GRANFLOWD_TEST_STALL_FILE hook) and sends STOPPING=1 on SIGTERM;
// --restore-latest continues from the newest complete checkpoint, skipping a
// truncated one, and from the scene when there is none. Real processes in a
// private network namespace (deploy/netns-launch).
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include <fmt/format.h>

#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace granflow::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kScene = GRANFLOW_SOURCE_DIR "/config/tests/silo_small.toml";

TEST(DaemonSystemd, UnitFilePassesSystemdAnalyzeVerify) {
  TempDir tmp;
  // The unit as shipped, with ExecStart pointing at this build (verify checks
  // that the binary exists); an instance name, as systemctl would start it.
  std::ifstream in(GRANFLOW_SOURCE_DIR "/deploy/systemd/granflowd@.service");
  std::string unit((std::istreambuf_iterator<char>(in)), {});
  ASSERT_NE(unit.find("ExecStart=/usr/local/bin/granflowd "), std::string::npos);
  unit = std::regex_replace(unit, std::regex("/usr/local/bin/granflowd"), GRANFLOWD_BIN);
  for (const char* needed : {"Type=notify", "WatchdogSec=", "DynamicUser=yes", "ProtectSystem=strict",
                             "StateDirectory=granflow/%i", "NoNewPrivileges=yes", "PrivateTmp=yes",
                             "EnvironmentFile=/etc/granflow/%i.env", "--restore-latest %S/granflow/%i/checkpoints"})
    EXPECT_NE(unit.find(needed), std::string::npos) << needed;
  const std::string path = tmp.write("granflowd@silo_a.service", unit);
  const ProcessResult r = run_process({"/usr/bin/systemd-analyze", "verify", "--man=no", path});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out + r.err, "") << "systemd-analyze warns (it exits 0 on a value it ignores)";
}

/// The socket systemd would listen on: datagrams of "KEY=VALUE\n..." from the service.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) ADD_FAILURE() << "bind " << path;
  }
  ~NotifySocket() {
    close(fd_);
    unlink(path_.c_str());
  }
  /// The next datagram within `seconds`, or "" if none came.
  std::string receive(double seconds) {
    timeval tv{static_cast<time_t>(seconds), static_cast<suseconds_t>(1e6 * (seconds - std::floor(seconds)))};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[4096];
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(DaemonSystemd, NotifiesReadyWatchdogAndStoppingAndAStalledLoopStopsPinging) {
  TempDir tmp;
  NotifySocket notify(tmp.path() + "/notify.sock");
  const std::string stall = tmp.path() + "/stall";
  constexpr double kWatchdogSec = 1.0;
  // /usr/bin/env execs granflowd in place, so the daemon is the child itself (its pid is MAINPID).
  ChildProcess daemon({"/usr/bin/env", "NOTIFY_SOCKET=" + tmp.path() + "/notify.sock",
                       fmt::format("WATCHDOG_USEC={}", static_cast<long>(kWatchdogSec * 1e6)),
                       "GRANFLOWD_TEST_STALL_FILE=" + stall, GRANFLOWD_BIN, "--scene", kScene, "--unit", "notify",
                       "--domain", std::to_string(dds_domain::daemon_systemd), "--pace", "realtime",
                       "--bead-diameter", "0.01"});
  const std::string first = notify.receive(60);
  ASSERT_NE(first.find("READY=1"), std::string::npos) << "first message: '" << first << "'\n" << daemon.err();
  EXPECT_NE(first.find("STATUS=serving unit 'notify'"), std::string::npos) << first;

  // Pings: at least every WatchdogSec/2 over 3 s.
  auto last = Clock::now();
  double longest = 0;
  int pings = 0;
  for (const auto until = Clock::now() + std::chrono::seconds(3); Clock::now() < until;) {
    const std::string m = notify.receive(kWatchdogSec);
    const auto now = Clock::now();
    if (m != "WATCHDOG=1") {
      ADD_FAILURE() << "unexpected message '" << m << "'";
      continue;
    }
    longest = std::max(longest, std::chrono::duration<double>(now - last).count());
    last = now;
    ++pings;
  }
  EXPECT_GE(pings, 6);
  EXPECT_LE(longest, kWatchdogSec / 2) << "longest gap between WATCHDOG=1, s";

  // A stalled loop sends nothing (systemd would kill it after WatchdogSec); it pings again once it goes on.
  std::ofstream(stall) << "stall\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // a ping in flight before the stall
  while (!notify.receive(0.05).empty()) {
  }
  EXPECT_EQ(notify.receive(2 * kWatchdogSec), "") << "pings while the loop is stalled";
  fs::remove(stall);
  EXPECT_EQ(notify.receive(kWatchdogSec), "WATCHDOG=1") << "pings again after the stall";

  daemon.signal(SIGTERM);
  std::string m;
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < deadline && (m = notify.receive(1)).find("STOPPING=1") == std::string::npos) {
  }
  EXPECT_NE(m.find("STOPPING=1"), std::string::npos) << daemon.err();
  EXPECT_EQ(daemon.wait_for(20), 0) << daemon.err();
}

TEST(DaemonSystemd, WithoutNotifySocketNothingIsSent) {
  // The same daemon outside systemd: no NOTIFY_SOCKET, so no notification code runs (and none is logged).
  ChildProcess daemon({GRANFLOWD_BIN, "--scene", kScene, "--unit", "plain", "--domain",
                       std::to_string(dds_domain::daemon_systemd), "--pace", "max", "--duration", "1"});
  EXPECT_EQ(daemon.wait_for(60), 0) << daemon.err();
  EXPECT_EQ(daemon.err().find("systemd notification socket"), std::string::npos) << daemon.err();
}

/// granflowd on silo_small at full speed until `duration`, with `extra` arguments; its stderr.
ProcessResult run_daemon(double duration, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{GRANFLOWD_BIN, "--scene", kScene, "--unit", "restore", "--domain",
                                std::to_string(dds_domain::daemon_restore_latest), "--pace", "max",
                                "--duration", fmt::format("{:g}", duration)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run_process(argv);
}

TEST(DaemonSystemd, RestoreLatestTakesTheNewestCompleteCheckpointAndSkipsATruncatedOne) {
  TempDir tmp;
  const std::string dir = tmp.path() + "/checkpoints";
  // None yet: the scene from t = 0.
  ProcessResult r = run_daemon(1.0, {"--restore-latest", dir, "--checkpoint-every", "0.5", "--checkpoint-dir", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no complete checkpoint (0 skipped): starting the scene at t = 0"), std::string::npos) << r.err;
  // A second life continues from the newest (t = 1) to t = 2, writing more.
  r = run_daemon(2.0, {"--restore-latest", dir, "--checkpoint-every", "0.5", "--checkpoint-dir", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("continuing from \\S+checkpoint_step\\d+_t1\\.0\\d+\\.h5 at t = 1")))
      << r.err;

  // By modification time: the newest is t = 2; cut it as a crash mid-write would.
  std::vector<std::pair<fs::file_time_type, std::string>> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back({e.last_write_time(), e.path().string()});
  std::sort(files.rbegin(), files.rend());
  ASSERT_GE(files.size(), 3u);
  const std::string newest = files[0].second, second = files[1].second;
  EXPECT_NE(newest.find("_t2.0"), std::string::npos) << newest;
  fs::resize_file(newest, fs::file_size(newest) / 2);
  r = run_daemon(2.2, {"--restore-latest", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skipping " + newest), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("continuing from " + second), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(1 newer skipped)"), std::string::npos) << r.err;

  // Every checkpoint unreadable: the scene again, not a failure.
  for (const auto& [when, path] : files) fs::resize_file(path, 100);
  r = run_daemon(0.2, {"--restore-latest", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(fmt::format("no complete checkpoint ({} skipped)", files.size())), std::string::npos) << r.err;
}

TEST(DaemonSystemd, ARestartRecordsBesideThePreviousRecordingNotOverIt) {
  // The unit's --record path is the same in every life of the service: the
  // second life must keep the first's file and write the next part.
  TempDir tmp;
  const std::string first = tmp.path() + "/recordings/session.h5";  // recordings/ does not exist yet
  ProcessResult r = run_daemon(0.3, {"--record", first});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(first)) << r.err;
  const auto size = fs::file_size(first);
  const auto written = fs::last_write_time(first);
  r = run_daemon(0.3, {"--record", first});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::file_size(first), size);
  EXPECT_EQ(fs::last_write_time(first), written) << "the first life's recording was rewritten";
  EXPECT_TRUE(fs::exists(tmp.path() + "/recordings/session-001.h5")) << r.err;
}

}  // namespace
}  // namespace granflow::test
