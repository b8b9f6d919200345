// granflowd --record (issue 6, tests 2 and 4 and the recording's layout):
// the session holds every command's fate in /commands, the Status and
// BoundaryState streams in /status and /state; a SWMR reader follows the
// file while the daemon writes it; rollover makes -001, -002 files that each
// open on their own; 20 SIGKILLs at seeded random moments (some mid-write, as
// the writer's journal shows) each lose at most the frames in flight, never
// one reported flushed, and leave a file that opens after the documented
// repair (h5clear -s --increment);
// an unwritable path and a file-size limit stop the recording (reported in
// Status, logged once) but not the daemon, and keep what was written; each
// part's XDMF sidecar, built while it was recorded, is the one its closed file
// gives, and one that cannot be written is logged and costs nothing else. Real processes in a private network namespace (deploy/netns-launch).
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <regex>
#include <thread>

#include <fmt/format.h>

#include "integration/daemon_client.hh"
#include "support/dds_domains.hh"
#include "io/write_journal.hh"
#include "io/xdmf_sidecar.hh"
#include "support/h5_read.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"
#include "support/write_journal_reader.hh"

using granflow::test::DaemonClient;
using granflow::test::member;
using granflow::test::text_member;
using granflow::test::start_daemon;
using granflow::test::TempDir;

namespace {


/// Number of times `needle` occurs in `text`.
size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// The largest N of the log lines "<prefix> N" in `log` (-1 if none).
long last_number_after(const std::string& log, const std::string& prefix) {
  long last = -1;
  const std::regex re(prefix + " ([0-9]+)");
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it)
    last = std::max(last, std::stol((*it)[1]));
  return last;
}

/// Every value of every frame's field arrays is finite and phi in [0, 1]
/// (a frame flushed in part would hold fill values: 0 or garbage).
void expect_complete_frames(const H5::H5File& f, size_t frames) {
  for (const char* name : {"phi", "velocity", "stress", "surface"}) {
    H5::DataSet ds = f.openDataSet(std::string("/frames/") + name);
    ASSERT_GE(granflow::test::dims(ds)[0], frames) << name;
    const std::vector<double> v = granflow::test::read_all(ds);
    const size_t per_frame = v.size() / granflow::test::dims(ds)[0];
    for (size_t i = 0; i < frames * per_frame; ++i) {
      ASSERT_TRUE(std::isfinite(v[i])) << name << " frame " << i / per_frame;
      if (std::string(name) == "phi") {
        ASSERT_TRUE(v[i] >= 0 && v[i] <= 1) << "frame " << i / per_frame << ": " << v[i];
      }
    }
    if (std::string(name) == "phi") {
      // Not all-zero frames: the pile is there.
      for (size_t k = 0; k < frames; ++k)
        EXPECT_GT(*std::max_element(v.begin() + k * per_frame, v.begin() + (k + 1) * per_frame), 0.3) << "frame " << k;
    }
  }
}

/// Where two texts part: "line N: <a's line> | <b's line>" ("" if equal), so a
/// failure names the place instead of printing both (they are large).
std::string first_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  const size_t at = size_t(std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first - a.begin());
  const size_t newline = at == 0 ? std::string::npos : a.rfind('\n', at - 1);
  const size_t line_start = newline == std::string::npos ? 0 : newline + 1;  // the same in both
  const auto line_of = [&](const std::string& t) { return t.substr(line_start, t.find('\n', line_start) - line_start); };
  return fmt::format("line {}: {} | {}", std::count(a.begin(), a.begin() + at, '\n') + 1, line_of(a), line_of(b));
}

/// h5dump of `file` in directory `dir`, with each dataset's storage (-p: a
/// virtual dataset's mappings, a chunked one's filters and size), named by its
/// path relative to `dir` (so the same file elsewhere dumps the same text).
std::string h5dump(const std::string& dir, const std::string& file) {
  const auto r = granflow::test::run_process({"/usr/bin/h5dump", "-p", file}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

/// The documented repair of a recording that was never closed (docs/session.md).
granflow::test::ProcessResult h5clear(const std::string& path) {
  return granflow::test::run_process({"/usr/bin/h5clear", "-s", "--increment", path});
}

}  // namespace

TEST(DaemonRecording, CommandsStatusStateAndALiveSwmrReader) {
  const int domain = granflow::test::dds_domain::recording_tables;
  TempDir dir;
  const std::string path = dir.file("run.h5");
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--set", "discrete.enabled=true", "--set", "container.depth=4", "--pace", "0.05", "--record", path, "--record-hz",
                              "20", "--status-hz", "10", "--record-particles-every", "0.5"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto first = client.wait_status(20, [](const granflow::Status& s) { return s.recorded_frames() >= 2; });
  ASSERT_TRUE(first) << daemon->err();
  EXPECT_EQ(first->recording(), "recording " + path);

  // A live reader: SWMR read while the daemon writes; the frame count grows.
  {
    H5::H5File live(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);
    H5::DataSet time = live.openDataSet("/frames/time");
    const hsize_t n0 = granflow::test::dims(time)[0];
    hsize_t n1 = n0;
    for (int i = 0; i < 50 && n1 < n0 + 5; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ASSERT_GE(H5Drefresh(time.getId()), 0);
      n1 = granflow::test::dims(time)[0];
    }
    EXPECT_GE(n1, n0 + 5) << "the live reader saw " << n0 << " then " << n1 << " frames";
    // Its last frame is complete: phi of that frame is there.
    H5::DataSet phi = live.openDataSet("/frames/phi");
    ASSERT_GE(H5Drefresh(phi.getId()), 0);
    EXPECT_GE(granflow::test::dims(phi)[0], n1);
    std::printf("live SWMR reader: %llu -> %llu frames\n", (unsigned long long)n0, (unsigned long long)n1);
  }

  // Commands: two accepted, two rejected (silo_small has no plate; a seq seen before).
  auto close = client.command(granflow::ORIFICE_CLOSE);
  auto ack = client.send(close);
  ASSERT_TRUE(ack && ack->accepted()) << daemon->err();
  auto push = client.command(granflow::SET_PUSH_SPEED);
  push.push_speed(0.1);
  ack = client.send(push);
  ASSERT_TRUE(ack && !ack->accepted());
  const std::string push_reason = ack->reason();
  ack = client.send(close);  // the same seq again
  ASSERT_TRUE(ack && !ack->accepted());
  const std::string duplicate_reason = ack->reason();
  auto open = client.command(granflow::ORIFICE_OPEN);
  open.orifice_width(5);
  ack = client.send(open);
  ASSERT_TRUE(ack && ack->accepted());
  auto last = client.wait_status(10, [&](const granflow::Status& s) { return s.recorded_frames() >= first->recorded_frames() + 10; });
  ASSERT_TRUE(last) << daemon->err();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait_for(20), 0) << daemon->err();

  H5::H5File f(path, H5F_ACC_RDONLY);
  EXPECT_EQ(granflow::test::int_attr(f, "format_version"), 2);
  EXPECT_EQ(granflow::test::string_attr(f, "writer"), "granflowd");
  EXPECT_EQ(granflow::test::string_attr(f, "unit"), "silo");
  EXPECT_EQ(granflow::test::int_attr(f, "part"), 0);
  EXPECT_EQ(granflow::test::string_attr(f, "previous"), "");
  EXPECT_EQ(granflow::test::double_attr(f, "bead_diameter")[0], 1e-3);

  H5::DataSet commands = f.openDataSet("/commands");
  const auto accepted = member<uint8_t>(commands, "accepted", H5::PredType::NATIVE_UINT8);
  const auto kind = member<int32_t>(commands, "kind", H5::PredType::NATIVE_INT32);
  const auto seq = member<uint64_t>(commands, "seq", H5::PredType::NATIVE_UINT64);
  const auto width = member<double>(commands, "orifice_width", H5::PredType::NATIVE_DOUBLE);
  const auto sim = member<double>(commands, "sim_time", H5::PredType::NATIVE_DOUBLE);
  const auto reason = text_member(commands, "reason", 128);
  const auto source = text_member(commands, "source", 64);
  ASSERT_EQ(accepted.size(), 4u);
  EXPECT_EQ(std::vector<uint8_t>(accepted.begin(), accepted.end()), (std::vector<uint8_t>{1, 0, 0, 1}));
  EXPECT_EQ(kind, (std::vector<int32_t>{granflow::ORIFICE_CLOSE, granflow::SET_PUSH_SPEED, granflow::ORIFICE_CLOSE,
                                        granflow::ORIFICE_OPEN}));
  EXPECT_EQ(seq, (std::vector<uint64_t>{close.seq(), push.seq(), close.seq(), open.seq()}));
  EXPECT_EQ(reason[0], "");
  EXPECT_EQ(reason[1], push_reason.substr(0, 127));
  EXPECT_EQ(reason[2], duplicate_reason.substr(0, 127));
  EXPECT_EQ(reason[3], "");
  EXPECT_EQ(width[3], 5.0);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(source[i], client.source());
  EXPECT_TRUE(std::is_sorted(sim.begin(), sim.end()));

  // Status and state: one row per published sample (10 Hz; the loop is slower between coupled steps).
  H5::DataSet status = f.openDataSet("/status"), state = f.openDataSet("/state");
  const auto health = text_member(status, "health", 16);
  const auto status_sim = member<double>(status, "sim_time", H5::PredType::NATIVE_DOUBLE);
  const auto status_wall = member<double>(status, "wall_time", H5::PredType::NATIVE_DOUBLE);
  EXPECT_GE(health.size(), 5u);
  EXPECT_EQ(health.back(), "ok");
  EXPECT_TRUE(std::is_sorted(status_sim.begin(), status_sim.end()));
  EXPECT_TRUE(std::is_sorted(status_wall.begin(), status_wall.end()));
  const auto orifice_open = member<uint8_t>(state, "orifice_open", H5::PredType::NATIVE_UINT8);
  const auto rejected_reason = text_member(state, "last_rejected_reason", 128);
  EXPECT_GE(orifice_open.size(), 5u);
  EXPECT_NE(std::find(orifice_open.begin(), orifice_open.end(), 0), orifice_open.end()) << "no closed state";
  EXPECT_EQ(orifice_open.back(), 1);
  EXPECT_NE(std::find(rejected_reason.begin(), rejected_reason.end(), duplicate_reason.substr(0, 127)),
            rejected_reason.end());

  // Frames: every one flushed is in the file, with its wall time; snapshots every 0.5 tau.
  const auto time = granflow::test::read_all(f.openDataSet("/frames/time"));
  const auto wall = granflow::test::read_all(f.openDataSet("/frames/wall_time"));
  EXPECT_GE(time.size(), last->recorded_frames());
  EXPECT_EQ(wall.size(), time.size());
  EXPECT_TRUE(std::is_sorted(time.begin(), time.end()));
  EXPECT_TRUE(std::is_sorted(wall.begin(), wall.end()));
  EXPECT_EQ(time[0], 0.0);
  expect_complete_frames(f, time.size());
  const auto snap_time = granflow::test::read_all(f.openDataSet("/particles/all/position/time"));
  ASSERT_GE(snap_time.size(), 2u);
  EXPECT_EQ(snap_time[0], 0.0);
  // None skipped: snapshot k at 0.5 k tau or a little later (one waits while the writer is busy).
  for (size_t k = 1; k < snap_time.size(); ++k) {
    EXPECT_GE(snap_time[k], 0.5 * k - 1e-9) << k;
    EXPECT_LT(snap_time[k], 0.5 * (k + 1)) << k;
  }
  std::printf("recorded %zu frames, %zu snapshots, %zu status and %zu state rows over %.2f s\n", time.size(),
              snap_time.size(), health.size(), orifice_open.size(), wall.back());
}

TEST(DaemonRecording, RolloverAndResetMakeNumberedPartsThatOpenAlone) {
  const int domain = granflow::test::dds_domain::recording_rollover;
  TempDir dir;
  const std::string path = dir.file("run.h5");
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--pace", "0.05", "--record", path, "--record-hz", "20", "--status-hz", "10",
                              "--record-max-seconds", "1"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  ASSERT_TRUE(client.wait_status(20, [&](const granflow::Status& s) { return s.recording().find("run-002.h5") != std::string::npos; }))
      << daemon->err();
  // A reset starts the next part at t = 0.
  auto ack = client.send(client.command(granflow::RESET));
  ASSERT_TRUE(ack && ack->accepted()) << daemon->err();
  auto after = client.wait_status(20, [](const granflow::Status& s) { return s.sim_time() > 0.1; });
  ASSERT_TRUE(after);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait_for(20), 0) << daemon->err();

  std::vector<std::string> parts;
  for (int k = 0;; ++k) {
    const std::string p = k == 0 ? path : dir.file(fmt::format("run-{:03d}.h5", k));
    if (!std::filesystem::exists(p)) break;
    parts.push_back(p);
  }
  ASSERT_GE(parts.size(), 4u) << daemon->err();
  double last_time = -1;
  bool saw_reset = false;
  for (size_t k = 0; k < parts.size(); ++k) {
    SCOPED_TRACE(parts[k]);
    H5::H5File f(parts[k], H5F_ACC_RDONLY);  // each part opens by itself
    EXPECT_EQ(granflow::test::int_attr(f, "part"), int(k));
    EXPECT_EQ(granflow::test::string_attr(f, "previous"),
              k == 0 ? "" : std::filesystem::path(parts[k - 1]).filename().string());
    EXPECT_FALSE(granflow::test::string_attr(f.openGroup("/scene"), "toml").empty());
    EXPECT_GT(granflow::test::int_attr(f.openGroup("/grid"), "nx"), 0);
    const auto time = granflow::test::read_all(f.openDataSet("/frames/time"));
    ASSERT_GE(time.size(), 1u);
    expect_complete_frames(f, time.size());
    // A part starts with the boundary state as it was (its first /state row).
    EXPECT_GE(granflow::test::dims(f.openDataSet("/state"))[0], 1u);
    if (time.front() < last_time) {
      EXPECT_EQ(time.front(), 0.0) << "a part whose time goes back is the reset's";
      saw_reset = true;
    } else if (k > 0) {
      EXPECT_GT(time.front(), last_time);
    }
    last_time = time.back();
  }
  EXPECT_TRUE(saw_reset);
}

TEST(DaemonRecording, EachPartsSidecarIsTheOneItsClosedFileGives) {
  // The coupled silo recorded in parts of 1 s (closed by rollover, the last by
  // the stop), with particle snapshots. Each part's XDMF sidecar, built beside
  // the recording's writes, against write_xdmf_sidecar() on a copy of the
  // closed part (same file name, in a directory of its own): the XDMF text byte
  // for byte, the companion's h5dump (values and virtual mappings) the same.
  const int domain = granflow::test::dds_domain::recording_sidecar;
  TempDir dir;
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--set", "discrete.enabled=true", "--set", "container.depth=4", "--pace", "0.05",
                              "--record", dir.file("run.h5"), "--record-hz", "20", "--status-hz", "10",
                              "--record-particles-every", "0.5", "--record-max-seconds", "1"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  const auto third_part = [](const granflow::Status& s) { return s.recording().find("run-002.h5") != std::string::npos; };
  ASSERT_TRUE(client.wait_status(30, third_part)) << daemon->err();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait_for(20), 0) << daemon->err();

  const std::string offline_dir = dir.file("offline");
  std::filesystem::create_directories(offline_dir);
  int parts = 0;
  long snapshots = 0;
  for (int k = 0;; ++k) {
    const std::string name = k == 0 ? "run" : fmt::format("run-{:03d}", k);
    if (!std::filesystem::exists(dir.file(name + ".h5"))) break;
    SCOPED_TRACE(name);
    ++parts;
    const std::string copy = offline_dir + "/" + name + ".h5";
    std::filesystem::copy_file(dir.file(name + ".h5"), copy);
    const granflow::XdmfSidecar offline = granflow::write_xdmf_sidecar(copy);
    const std::string text = granflow::test::read_text(dir.file(name + ".xdmf"));
    EXPECT_EQ(first_difference(text, granflow::test::read_text(offline.xdmf_path)), "") << "the XDMF text";
    // Every frame of the part is listed (the offline sidecar reads them all).
    const H5::H5File part(dir.file(name + ".h5"), H5F_ACC_RDONLY);
    const long frames = long(granflow::test::dims(part.openDataSet("/frames/time"))[0]);
    EXPECT_EQ(long(count(text, "<Grid Name=\"frame ")), frames);
    EXPECT_EQ(offline.frames, frames);
    const std::string dumped = h5dump(dir.path(), name + ".xdmf.h5");
    EXPECT_NE(dumped.find("VIRTUAL"), std::string::npos) << "the dump shows no virtual dataset's mappings";
    EXPECT_EQ(first_difference(dumped, h5dump(offline_dir, name + ".xdmf.h5")), "") << "the companion's h5dump";
    snapshots += offline.snapshots;
    std::printf("%s: %ld frames, %ld snapshots listed, the same sidecar\n", name.c_str(), frames, offline.snapshots);
  }
  EXPECT_GE(parts, 3) << daemon->err();
  EXPECT_GT(snapshots, 0) << "no part listed a particle snapshot";
  // No sidecar temporaries (a companion being built is renamed into place or removed).
  EXPECT_EQ(granflow::test::temporary_files(dir.path()), std::vector<std::string>{});
}

TEST(DaemonRecording, ASidecarThatCannotBeWrittenLeavesTheRecordingWhole) {
  // The first part's companion cannot be put in place (a directory holds its
  // name): that part's sidecar is logged as not written, the part itself is
  // closed and complete, and the recording goes on with the next parts, their
  // sidecars written.
  const int domain = granflow::test::dds_domain::recording_sidecar_failure;
  TempDir dir;
  const std::string path = dir.file("run.h5");
  std::filesystem::create_directories(dir.file("run.xdmf.h5/taken"));
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--pace", "0.05", "--record", path, "--record-hz", "20", "--status-hz", "10",
                              "--record-max-seconds", "1"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  const auto third_part = [](const granflow::Status& s) { return s.recording().find("run-002.h5") != std::string::npos; };
  const auto later = client.wait_status(30, third_part);
  ASSERT_TRUE(later) << daemon->err();
  EXPECT_EQ(later->recording().rfind("recording ", 0), 0u) << later->recording();
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait_for(20), 0) << daemon->err();

  EXPECT_EQ(count(daemon->err(), "XDMF sidecar of " + path + " not written"), 1u) << daemon->err();
  EXPECT_EQ(count(daemon->err(), "recording stopped"), 0u) << daemon->err();
  EXPECT_FALSE(std::filesystem::exists(dir.file("run.xdmf"))) << "an XDMF file naming no companion";
  {
    const H5::H5File f(path, H5F_ACC_RDONLY);  // closed: opens without repair
    expect_complete_frames(f, granflow::test::dims(f.openDataSet("/frames/time"))[0]);
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("run-001.xdmf")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("run-001.xdmf.h5")));
  // No sidecar temporaries (a companion being built is renamed into place or removed).
  EXPECT_EQ(granflow::test::temporary_files(dir.path()), std::vector<std::string>{});
}

TEST(DaemonRecording, SigkillAtRandomMomentsKeepsEveryFlushedFrame) {
  // kKills SIGKILLs, each at a seeded random moment of a recording: the
  // coupled silo at --pace max recording a frame at every step (--record-hz
  // 1000 is faster than the steps) and a particle snapshot every 0.05 tau, so
  // the writer thread is busy much of the time and many kills land inside a
  // frame's or a snapshot's write. The writer journals each write before and
  // after (GRANFLOW_WRITE_JOURNAL, io/write_journal.hh): after each kill the
  // journal says what was reported on disk and whether a write was in progress.
  // Even kills land anywhere: a random 0..0.8 s after the first frame is on
  // disk. Odd kills are aimed at a write (a frame write takes ~1 ms, a small
  // part of the time): a random 0..0.6 ms after the journal shows a random
  // frame's write beginning (the test wakes on it through inotify).
  constexpr int kKills = 20;
  const int domain = granflow::test::dds_domain::recording_sigkill;
  std::mt19937 random(20261217);  // the moments are the same every run (the writer's timing is not)
  std::uniform_real_distribution<double> anywhere(0.0, 0.8);  // s after the first frame on disk
  std::uniform_int_distribution<long> aimed_frame(2, 60);
  std::uniform_real_distribution<double> aimed_delay(0.0, 0.6e-3);  // s after its "begin"
  int mid_frame = 0, mid_snapshot = 0;
  long frames_total = 0, lost_total = 0;
  for (int kill = 0; kill < kKills; ++kill) {
    SCOPED_TRACE(kill);
    const bool aimed = kill % 2 == 1;
    const long target = aimed_frame(random);
    const double delay = aimed ? aimed_delay(random) : anywhere(random);
    TempDir dir;
    const std::string path = dir.file("killed.h5"), journal_path = dir.file("journal");
    auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                               {"--set", "discrete.enabled=true", "--set", "container.depth=4", "--pace", "max",
                                "--record", path, "--record-hz", "1000", "--status-hz", "20",
                                "--record-particles-every", "0.05", "--log-level", "debug"},
                               {std::string(granflow::write_journal::kEnvironmentVariable) + "=" + journal_path});
    // The recording runs once the journal reports its first frame on disk.
    ASSERT_TRUE(granflow::test::wait_for_journal(journal_path, false, "frame", 1, 60)) << daemon->err();
    if (aimed) {
      ASSERT_TRUE(granflow::test::wait_for_journal(journal_path, true, "frame", target, 30)) << daemon->err();
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    daemon->signal(SIGKILL);
    const std::optional<int> exit = daemon->wait_for(10);
    ASSERT_TRUE(exit) << "still running after SIGKILL";
    EXPECT_EQ(*exit, 128 + SIGKILL) << "the daemon ended by itself, not by the kill\n" << daemon->err();
    const auto journal = granflow::test::read_write_journal(journal_path);
    ASSERT_FALSE(journal.lines.empty());
    const long flushed = journal.ended("frame"), begun = journal.begun("frame");
    const bool in_frame = journal.lines.back().begin && journal.lines.back().kind == "frame";
    const bool in_snapshot = journal.lines.back().begin && journal.lines.back().kind == "snapshot";
    mid_frame += in_frame;
    mid_snapshot += in_snapshot;
    for (const auto& line : journal.lines) EXPECT_EQ(line.path, path);

    // A normal open fails while the SWMR-write flag is set; the documented repair clears it.
    const auto repair = h5clear(path);
    ASSERT_EQ(repair.exit_code, 0) << repair.out << repair.err;
    H5::H5File f(path, H5F_ACC_RDONLY);
    const long frames = long(granflow::test::dims(f.openDataSet("/frames/time"))[0]);
    // Every frame reported on disk is there, complete; none that was never begun.
    EXPECT_GE(frames, flushed) << "fewer frames than the writer reported flushed";
    EXPECT_LE(frames, begun);
    if (in_frame) {
      EXPECT_TRUE(frames == begun || frames == begun - 1) << frames << " frames, writing " << begun;
    }
    expect_complete_frames(f, size_t(frames));
    const long snapshots = long(granflow::test::dims(f.openDataSet("/particles/all/position/time"))[0]);
    EXPECT_GE(snapshots, journal.ended("snapshot"));
    EXPECT_LE(snapshots, journal.begun("snapshot"));
    const auto snap_time = granflow::test::read_all(f.openDataSet("/particles/all/position/time"));
    const auto ids = granflow::test::read_all(f.openDataSet("/particles/all/id/value"));
    ASSERT_GE(ids.size(), size_t(snapshots));
    for (long k = 0; k < snapshots; ++k) {
      const size_t per = ids.size() / std::max<size_t>(1, granflow::test::dims(f.openDataSet("/particles/all/id/value"))[0]);
      EXPECT_GE(ids[k * per], 0) << "snapshot " << k << " has no first particle";
      EXPECT_TRUE(std::isfinite(snap_time[k]));
    }
    // In flight at most: the one being written and the one waiting (SessionRecorder::kMaxPendingFrames).
    const long handed = last_number_after(daemon->err(), "handed frame");
    EXPECT_LE(handed - frames, 2) << handed << " frames handed to the writer";
    frames_total += frames;
    lost_total += std::max(0L, handed - frames);
    const std::string when = aimed ? fmt::format("{:.3f} ms after frame {} began", 1e3 * delay, target)
                                   : fmt::format("{:.3f} s after the first frame", delay);
    std::printf("kill %2d %s: %ld frames on disk (%ld reported flushed, %ld begun, %ld handed), %ld snapshots; %s\n",
                kill, when.c_str(), frames, flushed, begun, handed, snapshots,
                in_frame ? "mid-frame" : in_snapshot ? "mid-snapshot" : "between writes");
  }
  std::printf("%d kills: %d mid-frame, %d mid-snapshot, %d between writes; %ld frames on disk, %ld handed but lost\n",
              kKills, mid_frame, mid_snapshot, kKills - mid_frame - mid_snapshot, frames_total, lost_total);
  EXPECT_GT(mid_frame + mid_snapshot, 0) << "no kill landed while a frame or snapshot was being written";
}

TEST(DaemonRecording, UnwritablePathIsReportedAndTheDaemonServesOn) {
  const int domain = granflow::test::dds_domain::recording_unwritable;
  TempDir dir;
  // A path under a regular file: no one can create it, root included.
  const std::string blocker = dir.write("file.h5", "not a directory\n");
  const std::string path = blocker + "/sub.h5";
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--pace", "0.05", "--record", path, "--status-hz", "10"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  auto failed = client.wait_status(20, [](const granflow::Status& s) { return s.recording().rfind("failed: ", 0) == 0; });
  ASSERT_TRUE(failed) << daemon->err();
  EXPECT_NE(failed->recording().find(path), std::string::npos) << failed->recording();
  EXPECT_EQ(failed->health(), "ok");  // the model is fine
  // Commands and Status go on, the model steps.
  auto ack = client.send(client.command(granflow::ORIFICE_CLOSE));
  ASSERT_TRUE(ack && ack->accepted()) << daemon->err();
  auto later = client.wait_status(10, [&](const granflow::Status& s) { return s.sim_time() > failed->sim_time() + 0.2; });
  ASSERT_TRUE(later) << daemon->err();
  EXPECT_EQ(later->recording(), failed->recording());
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(20), 0) << daemon->err();
  EXPECT_EQ(count(daemon->err(), "recording stopped"), 1u) << daemon->err();
}

TEST(DaemonRecording, FileSizeLimitStopsTheRecordingNotTheDaemon) {
  const int domain = granflow::test::dds_domain::recording_size_limit;
  TempDir dir;
  const std::string path = dir.file("limited.h5");
  // A finer grid for bigger frames (2250 cells).
  auto daemon = start_daemon(domain, "silo", "config/tests/silo_small.toml",
                             {"--set", "grid.h=1.0", "--pace", "0.05", "--record", path, "--record-hz", "50",
                              "--status-hz", "10"});
  DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon->err();
  ASSERT_TRUE(client.wait_status(20, [](const granflow::Status& s) { return s.recorded_frames() >= 2; }))
      << daemon->err();
  // RLIMIT_FSIZE on the running daemon (set now, so its DDS shared-memory
  // files already exist): 300 kB past the file's size; writes past it fail
  // with EFBIG (granflowd ignores SIGXFSZ).
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const long limit = st.st_size + 300000;
  ASSERT_EQ(granflow::test::run_process({"/usr/bin/prlimit", "--pid", std::to_string(daemon->pid()),
                                         "--fsize=" + std::to_string(limit)})
                .exit_code,
            0);
  auto failed = client.wait_status(30, [](const granflow::Status& s) { return s.recording().rfind("failed: ", 0) == 0; });
  ASSERT_TRUE(failed) << daemon->err();
  EXPECT_NE(failed->recording().find("File too large"), std::string::npos) << failed->recording();
  const uint64_t written = failed->recorded_frames();
  EXPECT_GT(written, 2u);
  auto ack = client.send(client.command(granflow::ORIFICE_CLOSE));
  ASSERT_TRUE(ack && ack->accepted()) << daemon->err();
  auto later = client.wait_status(10, [&](const granflow::Status& s) { return s.sim_time() > failed->sim_time() + 0.2; });
  ASSERT_TRUE(later) << daemon->err();
  EXPECT_EQ(later->recorded_frames(), written) << "frames counted after the failure";
  EXPECT_EQ(later->recording(), failed->recording());
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(20), 0) << daemon->err();
  EXPECT_EQ(count(daemon->err(), "recording stopped"), 1u) << daemon->err();

  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_LE(st.st_size, limit);
  // What was written stays readable (after the repair: the file was never closed).
  const auto repair = h5clear(path);
  ASSERT_EQ(repair.exit_code, 0) << repair.out << repair.err;
  H5::H5File f(path, H5F_ACC_RDONLY);
  const size_t frames = granflow::test::dims(f.openDataSet("/frames/time"))[0];
  EXPECT_GE(frames, written);
  EXPECT_LE(frames, written + 1);  // a failure in the time entry's own flush may leave it on disk
  expect_complete_frames(f, frames);
  std::printf("file-size limit %ld bytes: %zu frames readable in %lld bytes\n", limit, frames, (long long)st.st_size);
}
