// granreplay as a real child process (issue 6): a replay of a session file
// publishes the recorded FieldFrames byte for byte at the recorded timing
// scaled by --rate; granctl replay pause/resume/step/seek change what it
// publishes and are acked; granctl status/watch/state show a replay as they
// show the daemon, with health "replay"; a v2 recording's wall times, Status
// and BoundaryState rows are what it replays; `granreplay info` summarises a
// session and exits 65 on a truncated or non-HDF5 file. Sessions are made
// by the real `granflow run` (v1) and, for v2, by tests/integration/make_v2_session.py
// (h5py). This binary runs in a private network namespace (deploy/netns-launch).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <H5Cpp.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/participant.hh"
#include "granctl_processes.hh"
#include "granflowPubSubTypes.h"
#include "integration/daemon_client.hh"
#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace fdds = eprosima::fastdds::dds;
using granflow::dds::Participant;
using granflow::dds::TopicKind;
using granflow::test::ChildProcess;
using granflow::test::granctl;
using granflow::test::granctl_args;
using granflow::test::run_process;
using granflow::test::TempDir;
namespace domain = granflow::test::dds_domain;
using Clock = std::chrono::steady_clock;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Wall seconds per tau for beads of `d` metres (granflowd's seconds_per_tau).
double seconds_per_tau(double d) { return std::sqrt(d / 9.81); }

/// `granflow run` of column_small with its orifice open (the column drains,
/// so every frame differs), `frames` frames every `every` tau, into `path`.
void make_session(const std::string& path, int frames, double every) {
  const auto r = run_process({GRANFLOW_BIN, "run", std::string(GRANFLOW_SOURCE_DIR) + "/config/tests/column_small.toml",
                              "--set", "orifice.open=true", "--duration", std::to_string(every * (frames - 1)),
                              "--frame-every", std::to_string(every), "--quiet", "--out", path});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

/// The FieldFrame a live daemon of `unit` published for frame `index` of a
/// session file, read with the HDF5 C++ API straight from the file.
granflow::FieldFrame frame_from_file(const std::string& path, size_t index, const std::string& unit) {
  H5::H5File file(path, H5F_ACC_RDONLY);
  H5::Group g = file.openGroup("/grid");
  int nx, ny, nz;
  double h, hy;
  std::array<double, 3> origin;
  g.openAttribute("nx").read(H5::PredType::NATIVE_INT, &nx);
  g.openAttribute("ny").read(H5::PredType::NATIVE_INT, &ny);
  g.openAttribute("nz").read(H5::PredType::NATIVE_INT, &nz);
  g.openAttribute("h").read(H5::PredType::NATIVE_DOUBLE, &h);
  g.openAttribute("hy").read(H5::PredType::NATIVE_DOUBLE, &hy);
  g.openAttribute("origin").read(H5::PredType::NATIVE_DOUBLE, origin.data());
  const auto scalar = [&](const char* name, const H5::PredType& type, void* out) {
    H5::DataSet ds = file.openDataSet(name);
    H5::DataSpace space = ds.getSpace();
    hsize_t start = index, count = 1;
    space.selectHyperslab(H5S_SELECT_SET, &count, &start);
    H5::DataSpace mem(1, &count);
    ds.read(out, type, mem, space);
  };
  double time;
  int64_t step;
  scalar("/frames/time", H5::PredType::NATIVE_DOUBLE, &time);
  scalar("/frames/step", H5::PredType::NATIVE_INT64, &step);
  const auto field = [&](const char* name, hsize_t components) {
    H5::DataSet ds = file.openDataSet(name);
    H5::DataSpace space = ds.getSpace();
    std::vector<hsize_t> start{index, 0, 0, 0}, count{1, hsize_t(nz), hsize_t(ny), hsize_t(nx)};
    if (components) start.push_back(0), count.push_back(components);
    space.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    std::vector<float> v(size_t(nx) * ny * nz * (components ? components : 1));
    const hsize_t n = v.size();
    H5::DataSpace mem(1, &n);
    ds.read(v.data(), H5::PredType::NATIVE_FLOAT, mem, space);
    return v;
  };
  granflow::FieldFrame f;
  f.unit(unit);
  f.step(static_cast<uint64_t>(step));
  f.sim_time(time);
  f.nx(nx), f.ny(ny), f.nz(nz);
  f.h(h), f.hy(hy);
  f.origin(origin);
  f.phi(field("/frames/phi", 0));
  f.velocity(field("/frames/velocity", 3));
  f.stress(field("/frames/stress", 6));
  f.surface(field("/frames/surface", 0));
  // Sessions written before /frames/solid existed replay solid 0 (docs/granreplay.md).
  f.solid(file.nameExists("/frames/solid") ? field("/frames/solid", 0)
                                          : std::vector<float>(size_t(nx) * ny * nz, 0.0f));
  return f;
}

/// Frame times of a session file (tau).
std::vector<double> frame_times(const std::string& path) {
  H5::H5File file(path, H5F_ACC_RDONLY);
  H5::DataSet ds = file.openDataSet("/frames/time");
  hsize_t n = 0;
  ds.getSpace().getSimpleExtentDims(&n);
  std::vector<double> t(n);
  ds.read(t.data(), H5::PredType::NATIVE_DOUBLE);
  return t;
}

/// The CDR bytes of a FieldFrame, as it goes on the wire.
std::vector<unsigned char> serialized(granflow::FieldFrame frame) {
  granflow::FieldFramePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&frame)());
  EXPECT_TRUE(type.serialize(&frame, &payload));
  return std::vector<unsigned char>(payload.data, payload.data + payload.length);
}

/// A subscriber of one unit's fields that keeps every frame with the time its
/// writer wrote it (the sample's source timestamp, s of the system clock): the
/// replay's pacing, which a late wake-up of this reader does not blur.
class FrameRecorder : public fdds::DataReaderListener {
 public:
  FrameRecorder(Participant& participant, const std::string& unit)
      : participant_(participant), reader_(participant.create_reader(unit, TopicKind::fields, this)) {}
  ~FrameRecorder() override {
    reader_->set_listener(nullptr);
    participant_.delete_reader(reader_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    granflow::FieldFrame frame;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&frame, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        std::lock_guard lock(mutex_);
        frames_.push_back(frame);
        written_.push_back(1e-9 * double(info.source_timestamp.to_ns()));
      }
  }
  size_t count() {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }
  std::vector<granflow::FieldFrame> frames() {
    std::lock_guard lock(mutex_);
    return frames_;
  }
  /// Write time of each frame, s (system clock).
  std::vector<double> written() {
    std::lock_guard lock(mutex_);
    return written_;
  }
  /// Waits up to `seconds` for at least `n` frames.
  bool wait_for(size_t n, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      if (count() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return count() >= n;
  }
  bool wait_for_writer(double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    fdds::SubscriptionMatchedStatus s{};
    while (Clock::now() < end) {
      reader_->get_subscription_matched_status(s);
      if (s.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  Participant& participant_;
  fdds::DataReader* reader_;
  std::mutex mutex_;
  std::vector<granflow::FieldFrame> frames_;
  std::vector<double> written_;
};

std::unique_ptr<ChildProcess> start_replay(std::vector<std::string> args) {
  args.insert(args.begin(), GRANREPLAY_BIN);
  return std::make_unique<ChildProcess>(args);
}

/// How the frames' write times compare with the offsets they were due at.
struct TimingError {
  double span = 0, expected_span = 0;  ///< s from the first to the last frame: written, due
  double worst = 0;                    ///< s: the largest |written - due| of one frame (offsets from the first)
  double worst_relative = 0;           ///< that error over its offset
  size_t off = 0;                      ///< frames off by more than 20 % of their offset + 10 ms
  double span_error() const { return span / expected_span - 1; }
};

/// `due[k]`: s after frame 0 that frame k was due.
TimingError timing_error(const std::vector<double>& written, const std::vector<double>& due) {
  TimingError e;
  for (size_t k = 1; k < written.size() && k < due.size(); ++k) {
    const double got = written[k] - written[0];
    const double err = std::abs(got - due[k]);
    if (err > e.worst) e.worst = err, e.worst_relative = err / due[k];
    if (err > 0.2 * due[k] + 0.01) ++e.off;
  }
  e.span = written.back() - written.front();
  e.expected_span = due[written.size() - 1];
  return e;
}

/// The whole run within 20 % of its recorded (scaled) length, and at most one
/// frame in ten off by more than 20 % of its offset: a loaded machine (CI)
/// wakes a process late now and then.
void expect_scaled_timing(const TimingError& e, size_t frames, const std::string& what) {
  EXPECT_LT(std::abs(e.span_error()), 0.2) << what << ": " << e.span << " s for " << e.expected_span << " s";
  EXPECT_LE(e.off, frames / 10) << what << ": frames off by more than 20 %; worst " << 1e3 * e.worst << " ms";
  std::cout << what << ": " << frames - 1 << " intervals in " << e.span << " s (expected " << e.expected_span
            << " s, error " << 100 * e.span_error() << " %); worst frame offset error " << 1e3 * e.worst << " ms ("
            << 100 * e.worst_relative << " % of its offset); " << e.off << " frames off by > 20 %\n";
}

/// Starts the clock of a replay started with --wait-for-reader --start-paused
/// once `recorder` is matched from its side too (discovery is asymmetric: a
/// frame written before the reader has matched the writer is lost to it),
/// by `granctl replay resume`.
void resume_when_matched(FrameRecorder& recorder, ChildProcess& replay, const std::string& unit, int domain) {
  ASSERT_TRUE(recorder.wait_for_writer(30)) << replay.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // granreplay's side of the match
  const auto r = granctl(granctl_args(unit, domain, 20, {"replay", "resume"})).result;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << replay.err();
}

/// Ends a replay with SIGTERM and checks it stops cleanly (exit 0) within a few seconds.
void stop_replay(ChildProcess& replay) {
  replay.signal(SIGTERM);
  const auto rc = replay.wait_for(10);
  ASSERT_TRUE(rc) << "granreplay did not stop on SIGTERM\n" << replay.err();
  EXPECT_EQ(*rc, 0) << replay.err();
}

/// Runs make_v2_session.py: `v1` (a granflow run file) -> `v2` with wall
/// times, /status, /state and /commands (see the script for the values).
void make_v2(const std::string& v1, const std::string& v2) {
  const auto r = run_process({PYTHON3, std::string(GRANFLOW_SOURCE_DIR) + "/tests/integration/make_v2_session.py", v1, v2});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

}  // namespace

// Issue 6, test 1 (on `granflow run` files until granflowd records): the
// frames arrive byte-equal to the file's, in order, written at the recorded timing
// (sim time x seconds per tau) divided by the rate, within 20 %.
TEST(GranreplayPlay, FramesAreByteEqualAtTheScaledTimingForTwoRates) {
  TempDir tmp;
  const std::string session = tmp.file("run.h5");
  ASSERT_NO_FATAL_FAILURE(make_session(session, 20, 0.2));
  const std::vector<double> times = frame_times(session);
  ASSERT_EQ(times.size(), 20u);
  // m: 0.505 s per tau, so a frame every 101 ms at rate 1, 25 ms at rate 4
  // (frames are keep-last 1: much faster and a loaded machine drops some, as from the daemon).
  const double bead = 2.5;
  const double spt = seconds_per_tau(bead);
  std::vector<std::vector<unsigned char>> expected;
  for (size_t i = 0; i < times.size(); ++i) expected.push_back(serialized(frame_from_file(session, i, "replay1")));

  Participant participant(domain::granreplay_frames, "replay_test", {});
  for (const double rate : {1.0, 4.0}) {
    SCOPED_TRACE("rate " + std::to_string(rate));
    FrameRecorder recorder(participant, "replay1");
    auto replay = start_replay({"play", session, "--unit", "replay1", "--domain",
                                std::to_string(domain::granreplay_frames), "--rate", std::to_string(rate),
                                "--bead-diameter", std::to_string(bead), "--wait-for-reader", "--start-paused",
                                "--quiet"});
    ASSERT_NO_FATAL_FAILURE(resume_when_matched(recorder, *replay, "replay1", domain::granreplay_frames));
    const double expected_span = (times.back() - times.front()) * spt / rate;
    ASSERT_TRUE(recorder.wait_for(20, 30 + 2 * expected_span)) << recorder.count() << " frames\n" << replay->err();
    const auto rc = replay->wait_for(10);
    ASSERT_TRUE(rc) << "granreplay did not end after the last frame\n" << replay->err();
    EXPECT_EQ(*rc, 0) << replay->err();
    const auto frames = recorder.frames();
    const auto written = recorder.written();
    ASSERT_EQ(frames.size(), 20u) << "every frame once, none twice";
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].sim_time(), times[i]) << "frame " << i;
      EXPECT_TRUE(serialized(frames[i]) == expected[i]) << "frame " << i << " differs from the file's bytes";
    }
    // Timing: each arrival against its recorded offset / rate.
    std::vector<double> due;
    for (const double t : times) due.push_back((t - times[0]) * spt / rate);
    expect_scaled_timing(timing_error(written, due), frames.size(), "granflow run file, rate " + std::to_string(rate));
  }
}

// Issue 6 (replay control): a paused replay publishes nothing; step publishes
// exactly one frame; seek jumps the sim time (pause kept); resume plays on;
// each is acked, and a seek past the end is rejected with its reason.
TEST(GranreplayControl, PauseResumeStepAndSeekChangeWhatIsPublishedAndAreAcked) {
  TempDir tmp;
  const std::string session = tmp.file("run.h5");
  ASSERT_NO_FATAL_FAILURE(make_session(session, 61, 0.1));
  const std::vector<double> times = frame_times(session);
  ASSERT_EQ(times.size(), 61u);
  const int d = domain::granreplay_control;
  Participant participant(d, "replay_test", {});
  FrameRecorder recorder(participant, "replay2");
  auto replay = start_replay({"play", session, "--unit", "replay2", "--domain", std::to_string(d), "--bead-diameter",
                              "1", "--rate", "0.5", "--start-paused", "--hold", "--quiet"});  // a frame every 64 ms
  ASSERT_TRUE(recorder.wait_for_writer(30)) << replay->err();
  const auto ctl = [&](std::vector<std::string> args) {
    return granctl(granctl_args("replay2", d, 10, args)).result;
  };

  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_EQ(recorder.count(), 0u) << "paused from the start: no frame";

  auto r = ctl({"replay", "step"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << replay->err();
  EXPECT_TRUE(contains(r.out, "accepted: replay step")) << r.out;
  ASSERT_TRUE(recorder.wait_for(1, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(recorder.count(), 1u) << "step publishes exactly one frame";
  EXPECT_EQ(recorder.frames()[0].sim_time(), times[0]);

  r = ctl({"replay", "step"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_TRUE(recorder.wait_for(2, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(recorder.count(), 2u);
  EXPECT_EQ(recorder.frames()[1].sim_time(), times[1]);

  r = ctl({"--json", "replay", "seek", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "\"result\": \"accepted\"")) << r.out;
  EXPECT_TRUE(contains(r.out, "\"kind\": \"replay_seek\"")) << r.out;
  EXPECT_TRUE(contains(r.out, "\"seek_time\": 2")) << r.out;
  ASSERT_TRUE(recorder.wait_for(3, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(recorder.count(), 3u) << "seek publishes the frame it jumps to and stays paused";
  const double jumped = recorder.frames()[2].sim_time();
  EXPECT_GE(jumped, 2.0 - 1e-9);
  EXPECT_LT(jumped, 2.1);
  EXPECT_TRUE(contains(r.out, "\"sim_time_applied\": ")) << r.out;

  r = ctl({"replay", "resume"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_TRUE(recorder.wait_for(8, 5)) << "resumed: frames flow";
  r = ctl({"replay", "pause"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // a frame in flight at the pause
  const size_t at_pause = recorder.count();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_EQ(recorder.count(), at_pause) << "paused: no new frames";
  const auto frames = recorder.frames();
  for (size_t i = 3; i < frames.size(); ++i)
    EXPECT_GT(frames[i].sim_time(), frames[i - 1].sim_time()) << "resumed after the seek target, in order";
  EXPECT_LT(frames.back().sim_time(), times.back()) << "paused before the end";

  r = ctl({"replay", "seek", "999"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "rejected: replay seek 999")) << r.out;
  EXPECT_TRUE(contains(r.out, "after the last frame played")) << r.out;

  // No granreplay of another unit: 69 after the timeout, as for the daemon.
  const auto none = granctl(granctl_args("other", d, 1, {"replay", "pause"}));
  EXPECT_EQ(none.result.exit_code, 69) << none.result.err;
  EXPECT_TRUE(contains(none.result.err, "no granreplay of unit 'other'")) << none.result.err;
  stop_replay(*replay);
}

// Issue 6 (granctl against a replay): status, state and watch print as for a
// live daemon, with health "replay" and the file named.
TEST(GranreplayGranctl, StatusStateAndWatchShowTheReplay) {
  TempDir tmp;
  const std::string session = tmp.file("watched.h5");
  ASSERT_NO_FATAL_FAILURE(make_session(session, 20, 0.1));
  const int d = domain::granreplay_granctl;
  auto replay = start_replay({"play", session, "--unit", "replay3", "--domain", std::to_string(d), "--bead-diameter",
                              "1", "--loop", "--quiet"});
  auto status = granctl(granctl_args("replay3", d, 20, {"status"})).result;
  ASSERT_EQ(status.exit_code, 0) << status.out << status.err << replay->err();
  EXPECT_TRUE(contains(status.out, "unit             replay3")) << status.out;
  EXPECT_TRUE(contains(status.out, "health           replay: replay of watched.h5")) << status.out;
  EXPECT_TRUE(contains(status.out, "sim time")) << status.out;

  auto json = granctl(granctl_args("replay3", d, 20, {"--json", "status"})).result;
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(contains(json.out, "\"health\": \"replay\"")) << json.out;

  auto state = granctl(granctl_args("replay3", d, 20, {"state"})).result;
  ASSERT_EQ(state.exit_code, 0) << state.out << state.err;
  EXPECT_TRUE(contains(state.out, "orifice        open, width 2 d")) << "the scene's orifice: " << state.out;

  // Frames come every 32 ms: the status line shows the Status from the
  // first frames on that arrive after the (transient-local) Status did.
  auto watch = granctl(granctl_args("replay3", d, 20, {"watch", "--frames", "15", "--colors", "plain"})).result;
  ASSERT_EQ(watch.exit_code, 0) << watch.out << watch.err;
  EXPECT_TRUE(contains(watch.out, "replay3  t = ")) << watch.out;
  EXPECT_TRUE(contains(watch.out, "| replay  rtf")) << watch.out;
  EXPECT_TRUE(contains(watch.out, "| orifice open 2 d")) << watch.out;
  stop_replay(*replay);
}

// A v2 recording (wall times, /status, /state, /commands): frames follow the
// recorded wall times (not sim time), the Status and BoundaryState rows are
// republished (health "replay", the recorded health in the message), and
// info lists the commands and summarises the status.
TEST(GranreplayPlay, V2RecordingIsTimedByWallTimeAndRepublishesStatusAndState) {
  TempDir tmp;
  const std::string v1 = tmp.file("v1.h5"), v2 = tmp.file("v2.h5");
  ASSERT_NO_FATAL_FAILURE(make_session(v1, 12, 0.1));
  ASSERT_NO_FATAL_FAILURE(make_v2(v1, v2));
  // make_v2_session.py: frame k at wall time 0.1 k s for k < 6, then 0.5 + 0.05 (k - 5) s;
  // status rows every 0.25 s (particles 700 + k, health ok but the last, row 3, lagging);
  // state rows at 0 and 0.55 s (orifice width 2, then 3.25).
  std::vector<double> wall(12);
  for (int k = 0; k < 12; ++k) wall[k] = k < 6 ? 0.1 * k : 0.5 + 0.05 * (k - 5);
  const int d = domain::granreplay_v2;
  Participant participant(d, "replay_test", {});
  FrameRecorder recorder(participant, "recorded");  // the file's unit
  granflow::test::DaemonClient client(d, "recorded");
  auto replay = start_replay(
      {"play", v2, "--domain", std::to_string(d), "--rate", "1", "--wait-for-reader", "--start-paused", "--quiet"});
  ASSERT_NO_FATAL_FAILURE(resume_when_matched(recorder, *replay, "recorded", d));
  ASSERT_TRUE(recorder.wait_for(12, 30)) << recorder.count() << "\n" << replay->err();
  const auto rc = replay->wait_for(10);
  ASSERT_TRUE(rc) << replay->err();
  EXPECT_EQ(*rc, 0) << replay->err();
  expect_scaled_timing(timing_error(recorder.written(), wall), 12, "v2 file by its wall times, rate 1");
  const auto frames = recorder.frames();
  for (size_t k = 0; k < 12; ++k)
    EXPECT_TRUE(serialized(frames[k]) == serialized(frame_from_file(v2, k, "recorded"))) << "frame " << k;

  // The rows as republished: the last Status and BoundaryState (transient-local
  // while the replay ran; the client read them as they came).
  auto status = client.wait_status(5, [](const granflow::Status& s) { return s.particles() == 703; });
  ASSERT_TRUE(status) << "the last row (particles 703)";
  EXPECT_EQ(status->health(), "replay");
  EXPECT_TRUE(contains(status->health_message(), "replay of v2.h5")) << status->health_message();
  EXPECT_TRUE(contains(status->health_message(), "(recorded: lagging: slow disk)")) << status->health_message();
  EXPECT_EQ(status->discharged(), 53u);
  EXPECT_NEAR(status->sim_time(), 0.3, 1e-12);
  auto state = client.wait_state(5, [](const granflow::BoundaryState& s) { return s.orifice_width() == 3.25; });
  ASSERT_TRUE(state) << "the second state row";
  EXPECT_EQ(state->last_accepted_source(), "granctl@test:1");
  EXPECT_EQ(state->last_accepted_seq(), 7u);

  const auto info = run_process({GRANREPLAY_BIN, "info", v2});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  std::cout << info.out;
  EXPECT_TRUE(contains(info.out, "granflow-session v2, written by granflowd")) << info.out;
  EXPECT_TRUE(contains(info.out, "unit            recorded")) << info.out;
  EXPECT_TRUE(contains(info.out, "3 received, 2 accepted, 1 rejected")) << info.out;
  EXPECT_TRUE(contains(info.out, "push --speed 0.05")) << info.out;
  EXPECT_TRUE(contains(info.out, "rejected (push speed 5 outside [-1, 1])")) << info.out;
  EXPECT_TRUE(contains(info.out, "lagging 1, ok 3")) << info.out;
  EXPECT_TRUE(contains(info.out, "of wall time")) << info.out;
}

// Issue 6, test 6: info on a session prints its summary; on a truncated copy
// and on a non-HDF5 file it exits 65 with a clear message, as for a
// missing file and an HDF5 file that is not a session.
TEST(GranreplayInfo, SummarisesASessionAndRejectsTruncatedAndNonHdf5Files) {
  TempDir tmp;
  const std::string session = tmp.file("run.h5");
  ASSERT_NO_FATAL_FAILURE(make_session(session, 20, 0.1));
  auto r = run_process({GRANREPLAY_BIN, "info", session});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;
  EXPECT_TRUE(contains(r.out, "granflow-session v1")) << r.out;
  EXPECT_TRUE(contains(r.out, "'column_small'")) << r.out;
  EXPECT_TRUE(contains(r.out, "frames          20 (steps 0 .. ")) << r.out;
  EXPECT_TRUE(contains(r.out, "t = 0 .. 1.9 tau")) << r.out;
  EXPECT_TRUE(contains(r.out, "no /commands")) << r.out;

  // Truncated: the first half of the file.
  const std::string truncated = tmp.file("truncated.h5");
  std::filesystem::copy_file(session, truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(session) / 2);
  r = run_process({GRANREPLAY_BIN, "info", truncated});
  EXPECT_EQ(r.exit_code, 65) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "truncated.h5: truncated HDF5 file")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const std::string text = tmp.write("notes.h5", "granflow session notes, not HDF5\n");
  r = run_process({GRANREPLAY_BIN, "info", text});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_TRUE(contains(r.err, "notes.h5: not an HDF5 file")) << r.err;

  r = run_process({GRANREPLAY_BIN, "info", tmp.file("absent.h5")});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_TRUE(contains(r.err, "absent.h5: no such file")) << r.err;

  const std::string other = tmp.file("other.h5");
  H5::H5File(other, H5F_ACC_TRUNC).createGroup("/grid");
  r = run_process({GRANREPLAY_BIN, "info", other});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_TRUE(contains(r.err, "not a granflow session file")) << r.err;

  // play refuses the same files with the same code, before opening DDS.
  r = run_process({GRANREPLAY_BIN, "play", truncated, "--domain", std::to_string(domain::granreplay_frames)});
  EXPECT_EQ(r.exit_code, 65) << r.err;
  r = run_process({GRANREPLAY_BIN, "play", session, "--rate", "0"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_TRUE(contains(r.err, "--rate 0")) << r.err;
  r = run_process({GRANREPLAY_BIN, "play", session, "--topics", "fields,pictures"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  r = run_process({GRANREPLAY_BIN, "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.out, "play")) << r.out;
}

// Issue 6, test 1 on a granflowd recording: the frames granflowd published
// live and recorded (--record), replayed, arrive byte-equal to the live ones
// (same CDR payload), at the recorded wall times divided by the rate (two
// rates, within 20 %). The daemon runs at a pace where the model steps every
// ~100 ms and publishes and records at 20 Hz, so every step is both published
// and recorded once and the two streams hold the same steps.
TEST(GranreplayRecorded, ReplayOfAGranflowdRecordingRepublishesTheLiveFramesByteForByte) {
  TempDir tmp;
  const std::string recording = tmp.file("live.h5");
  const int d = domain::granreplay_recorded;
  Participant participant(d, "replay_test", {});
  std::map<uint64_t, std::vector<unsigned char>> live;  // by step
  {
    FrameRecorder recorder(participant, "live");
    auto daemon = granflow::test::start_daemon(
        d, "live", "config/tests/column_small.toml",
        {"--set", "orifice.open=true", "--pace", "0.002", "--duration", "0.4", "--fields-hz", "20", "--record",
         recording});
    const auto rc = daemon->wait_for(90);
    ASSERT_TRUE(rc) << daemon->err();
    ASSERT_EQ(*rc, 0) << daemon->err();
    for (const auto& f : recorder.frames()) live[f.step()] = serialized(f);
    ASSERT_GE(live.size(), 15u) << "live frames seen\n" << daemon->err();
  }
  const std::vector<double> times = frame_times(recording);
  H5::H5File file(recording, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);
  std::vector<double> wall(times.size());
  file.openDataSet("/frames/wall_time").read(wall.data(), H5::PredType::NATIVE_DOUBLE);
  ASSERT_GE(times.size(), 20u) << "frames recorded";

  for (const double rate : {1.0, 2.0}) {
    SCOPED_TRACE("rate " + std::to_string(rate));
    FrameRecorder recorder(participant, "live");
    auto replay = start_replay({"play", recording, "--domain", std::to_string(d), "--rate", std::to_string(rate),
                                "--wait-for-reader", "--start-paused", "--quiet"});
    ASSERT_NO_FATAL_FAILURE(resume_when_matched(recorder, *replay, "live", d));
    const double expected_span = (wall.back() - wall.front()) / rate;
    ASSERT_TRUE(recorder.wait_for(times.size(), 30 + 2 * expected_span)) << recorder.count() << "\n" << replay->err();
    const auto rc = replay->wait_for(10);
    ASSERT_TRUE(rc) << replay->err();
    EXPECT_EQ(*rc, 0) << replay->err();
    const auto frames = recorder.frames();
    const auto written = recorder.written();
    ASSERT_EQ(frames.size(), times.size());
    size_t compared = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      EXPECT_EQ(frames[k].sim_time(), times[k]) << "frame " << k;
      const auto at = live.find(frames[k].step());
      if (at == live.end()) continue;  // published before the test's reader matched
      EXPECT_TRUE(serialized(frames[k]) == at->second) << "frame " << k << " (step " << frames[k].step()
                                                       << ") differs from the live one";
      ++compared;
    }
    EXPECT_GE(compared, 15u) << "replayed frames compared byte for byte with live ones";
    std::vector<double> due;
    for (const double w : wall) due.push_back((w - wall[0]) / rate);
    std::cout << "recorded by granflowd: " << frames.size() << " frames, " << compared
              << " byte-compared with the live ones\n";
    expect_scaled_timing(timing_error(written, due), frames.size(), "granflowd recording, rate " + std::to_string(rate));
  }
}
