// granctl against an in-test fake daemon: a DDS responder in this process
// that answers BoundaryCommands with CommandAcks (and BoundaryState), and
// publishes Status and FieldFrames, with behaviours a real daemon would not
// show on demand (never answering, answering someone else first, slow
// answers). granctl runs as a real child process; this test binary runs in
// a private network namespace (deploy/netns-launch), one DDS domain per case.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "dds/participant.hh"
#include "dds/reply_readers.hh"
#include "granctl_processes.hh"
#include "granflow.h"
#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/temp_dir.hh"

namespace fdds = eprosima::fastdds::dds;
using granflow::dds::Participant;
using granflow::dds::TopicKind;
using granflow::test::ChildProcess;
using granflow::test::granctl;
using granflow::test::granctl_args;
namespace domain = granflow::test::dds_domain;

namespace {

/// How the fake answers.
struct FakeBehaviour {
  bool answer = true;             ///< false: read commands, never ack
  bool foreign_acks_first = false;  ///< before each real ack, send acks for another source and another seq
  int delay_ms = 0;               ///< wait this long before acking
};

/// A stand-in for granflowd on `unit`: accepts a command unless its push
/// speed is not finite or |speed| > 1 (rejected with a reason), keeps a
/// BoundaryState, publishes it and one Status (both transient-local).
class FakeDaemon : public fdds::DataReaderListener {
 public:
  FakeDaemon(int domain, std::string unit, FakeBehaviour behaviour = {})
      : unit_(std::move(unit)), behaviour_(behaviour), participant_(domain, "fake_granflowd", {}) {
    state_.unit(unit_);
    state_.orifice_open(true);
    state_.orifice_width(6.5);
    state_.has_plate(true);
    state_.plate_height(1.25);
    state_.sim_time(3.5);
    acks_ = participant_.create_writer(unit_, TopicKind::ack, &ack_readers_);
    state_writer_ = participant_.create_writer(unit_, TopicKind::state);
    status_writer_ = participant_.create_writer(unit_, TopicKind::status);
    fields_ = participant_.create_writer(unit_, TopicKind::fields);
    state_writer_->write(&state_);
    granflow::Status status;
    status.unit(unit_);
    status.sim_time(3.5);
    status.health("ok");
    status.particles(1234);
    status.discharged(56);
    status.real_time_factor(0.75);
    granflow::PhaseSeconds phase;
    phase.name("relax");
    phase.seconds(0.25);
    status.phases().push_back(phase);
    status_writer_->write(&status);
    commands_ = participant_.create_reader(unit_, TopicKind::command, this);  // last: answers need the writers
  }
  ~FakeDaemon() override {
    stop_frames();
    participant_.delete_reader(commands_);  // no callback after this
  }

  void on_data_available(fdds::DataReader* reader) override {
    granflow::BoundaryCommand command;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard lock(mutex_);
        received_.push_back(command);
      }
      if (!behaviour_.answer) continue;
      // As granflowd: answer once the sender's ack reader is matched (acks are volatile).
      ack_readers_.wait_for_reader_of(granflow::dds::sender_of(info), std::chrono::seconds(2));
      if (behaviour_.delay_ms) std::this_thread::sleep_for(std::chrono::milliseconds(behaviour_.delay_ms));
      granflow::CommandAck ack;
      ack.unit(unit_);
      if (behaviour_.foreign_acks_first) {
        ack.source("granctl@elsewhere:1");  // same seq, another source
        ack.seq(command.seq());
        ack.accepted(false);
        ack.reason("not yours");
        acks_->write(&ack);
        ack.source(command.source());  // same source, another seq
        ack.seq(command.seq() + 1);
        acks_->write(&ack);
      }
      ack.source(command.source());
      ack.seq(command.seq());
      ack.sim_time_applied(3.5);
      const bool bad_speed = command.kind() == granflow::SET_PUSH_SPEED &&
                             !(std::isfinite(command.push_speed()) && std::abs(command.push_speed()) <= 1);
      ack.accepted(!bad_speed);
      ack.reason(bad_speed ? "push speed out of range (fake)" : "");
      if (!bad_speed && command.kind() == granflow::ORIFICE_CLOSE) state_.orifice_open(false);
      state_writer_->write(&state_);
      acks_->write(&ack);
    }
  }

  std::vector<granflow::BoundaryCommand> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

  /// Publishes `frame` (step increasing) every 50 ms from a thread until stop_frames().
  void start_frames(granflow::FieldFrame frame) {
    publishing_ = true;
    publisher_ = std::thread([this, frame]() mutable {
      for (uint64_t step = 1; publishing_; ++step) {
        frame.step(step);
        frame.sim_time(0.01 * step);
        fields_->write(&frame);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
  }
  void stop_frames() {
    publishing_ = false;
    if (publisher_.joinable()) publisher_.join();
  }

 private:
  std::string unit_;
  FakeBehaviour behaviour_;
  granflow::dds::ReplyReaders ack_readers_;  ///< before participant_: outlives the ack writer
  Participant participant_;
  fdds::DataWriter* acks_ = nullptr;
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataWriter* fields_ = nullptr;
  fdds::DataReader* commands_ = nullptr;
  granflow::BoundaryState state_;
  std::mutex mutex_;
  std::vector<granflow::BoundaryCommand> received_;
  std::atomic<bool> publishing_{false};
  std::thread publisher_;
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// A frame of nx x ny x nz cells: phi = 0.05 k (rises with z), velocity
/// (0, 0, -(i + 1) * 0.01 * (j + 1)), stress -(k + 1) * I.
granflow::FieldFrame test_frame(const std::string& unit, uint32_t nx, uint32_t ny, uint32_t nz) {
  granflow::FieldFrame f;
  f.unit(unit);
  f.nx(nx);
  f.ny(ny);
  f.nz(nz);
  f.h(2.5);
  f.hy(1.25);
  f.origin({0, 0, 0});
  const std::size_t cells = std::size_t(nx) * ny * nz;
  f.phi().resize(cells);
  f.velocity().assign(3 * cells, 0.0f);
  f.stress().assign(6 * cells, 0.0f);
  f.surface().assign(cells, -1.0f);
  for (uint32_t k = 0; k < nz; ++k)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i) {
        const std::size_t c = (std::size_t(k) * ny + j) * nx + i;
        f.phi()[c] = 0.05f * k;
        f.velocity()[3 * c + 2] = -0.01f * (i + 1) * (j + 1);
        for (int a = 0; a < 3; ++a) f.stress()[6 * c + a] = -float(k + 1);
      }
  return f;
}

int count(const std::string& text, const std::string& part) {
  int n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

}  // namespace

TEST(GranctlFake, AcceptedCommandExitsZeroWithItsOwnSourceAndSeq) {
  FakeDaemon fake(domain::granctl_fake_accept, "silo");
  const auto r = granctl(granctl_args("silo", domain::granctl_fake_accept, 10, {"--json", "orifice", "close"}));
  ASSERT_EQ(r.result.exit_code, 0) << r.result.out << r.result.err;
  const auto received = fake.received();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].kind(), granflow::ORIFICE_CLOSE);
  EXPECT_EQ(received[0].unit(), "silo");
  EXPECT_EQ(received[0].source().rfind("granctl@", 0), 0u) << received[0].source();
  EXPECT_GE(received[0].seq(), 1u);
  const std::string& out = r.result.out;
  EXPECT_TRUE(contains(out, "\"result\": \"accepted\"")) << out;
  EXPECT_TRUE(contains(out, "\"source\": \"" + received[0].source() + "\"")) << out;
  EXPECT_TRUE(contains(out, "\"seq\": " + std::to_string(received[0].seq()))) << out;
  EXPECT_EQ(count(out, "\n"), 1) << "one JSON object, one line: " << out;
  std::cout << "granctl ran " << r.seconds << " s: " << out;

  const auto open = granctl(granctl_args("silo", domain::granctl_fake_accept, 10, {"orifice", "open", "--width", "4"}));
  ASSERT_EQ(open.result.exit_code, 0) << open.result.err;
  EXPECT_TRUE(contains(open.result.out, "accepted: orifice open --width 4")) << open.result.out;
  const auto both = fake.received();
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[1].kind(), granflow::ORIFICE_OPEN);
  EXPECT_EQ(both[1].orifice_width(), 4.0);
  EXPECT_NE(both[1].source(), both[0].source()) << "each granctl process is its own source";
}

TEST(GranctlFake, RejectedCommandExitsOneAndPrintsTheReason) {
  FakeDaemon fake(domain::granctl_fake_reject, "silo");
  for (const char* speed : {"nan", "1e9", "-inf"}) {
    const auto r = granctl(granctl_args("silo", domain::granctl_fake_reject, 10, {"push", "--speed", speed}));
    EXPECT_EQ(r.result.exit_code, 1) << speed << ": " << r.result.out << r.result.err;
    EXPECT_TRUE(contains(r.result.out, "rejected: push --speed")) << r.result.out;
    EXPECT_TRUE(contains(r.result.out, "push speed out of range (fake)")) << r.result.out;
  }
  const auto received = fake.received();
  ASSERT_EQ(received.size(), 3u) << "granctl sends what it parsed; the daemon judges it";
  EXPECT_TRUE(std::isnan(received[0].push_speed()));
  EXPECT_EQ(received[1].push_speed(), 1e9);
  EXPECT_TRUE(std::isinf(received[2].push_speed()));

  const auto json = granctl(granctl_args("silo", domain::granctl_fake_reject, 10, {"--json", "push", "--speed", "nan"}));
  EXPECT_EQ(json.result.exit_code, 1);
  EXPECT_TRUE(contains(json.result.out, "\"result\": \"rejected\"")) << json.result.out;
  EXPECT_TRUE(contains(json.result.out, "\"push_speed\": null")) << "NaN is not JSON: " << json.result.out;
  EXPECT_TRUE(contains(json.result.out, "\"reason\": \"push speed out of range (fake)\"")) << json.result.out;
}

TEST(GranctlFake, NoDaemonOfTheUnitExits69AfterTheTimeout) {
  FakeDaemon fake(domain::granctl_fake_absent, "silo");  // a daemon, but of another unit
  for (const std::vector<std::string>& command : {std::vector<std::string>{"orifice", "close"},
                                                 {"state"}, {"status"}, {"watch", "--frames", "1"}}) {
    const auto r = granctl(granctl_args("other", domain::granctl_fake_absent, 1, command));
    EXPECT_EQ(r.result.exit_code, 69) << command[0] << ": " << r.result.out << r.result.err;
    EXPECT_TRUE(contains(r.result.err, "no daemon of unit 'other'")) << r.result.err;
    EXPECT_GE(r.seconds, 0.9) << "waits out --timeout 1";
    EXPECT_LT(r.seconds, 6.0);
  }
  EXPECT_TRUE(fake.received().empty()) << "nothing reaches the daemon of another unit";
  const auto json = granctl(granctl_args("other", domain::granctl_fake_absent, 0.5, {"--json", "pause"}));
  EXPECT_EQ(json.result.exit_code, 69);
  EXPECT_TRUE(contains(json.result.out, "\"result\": \"no_daemon\"")) << json.result.out;
}

TEST(GranctlFake, DaemonThatNeverAnswersExits69) {
  FakeDaemon fake(domain::granctl_fake_silent, "silo", {.answer = false});
  const auto r = granctl(granctl_args("silo", domain::granctl_fake_silent, 1.5, {"pause"}));
  EXPECT_EQ(r.result.exit_code, 69) << r.result.out << r.result.err;
  EXPECT_TRUE(contains(r.result.err, "did not acknowledge")) << r.result.err;
  EXPECT_EQ(fake.received().size(), 1u) << "the command was sent once (matched), never answered";
}

TEST(GranctlFake, WaitsForItsOwnAckIgnoringOthers) {
  FakeDaemon fake(domain::granctl_fake_foreign, "silo", {.foreign_acks_first = true});
  const auto r = granctl(granctl_args("silo", domain::granctl_fake_foreign, 10, {"--json", "resume"}));
  EXPECT_EQ(r.result.exit_code, 0) << "the rejections for another source / another seq are not its answer: "
                                   << r.result.out << r.result.err;
  EXPECT_TRUE(contains(r.result.out, "\"result\": \"accepted\"")) << r.result.out;
}

TEST(GranctlFake, StateAndStatusPrintTheLastSample) {
  FakeDaemon fake(domain::granctl_fake_state, "silo");
  const auto state = granctl(granctl_args("silo", domain::granctl_fake_state, 10, {"state"}));
  ASSERT_EQ(state.result.exit_code, 0) << state.result.err;
  EXPECT_TRUE(contains(state.result.out, "open, width 6.5 d")) << state.result.out;
  EXPECT_TRUE(contains(state.result.out, "height 1.25 d")) << state.result.out;
  const auto status = granctl(granctl_args("silo", domain::granctl_fake_state, 10, {"--json", "status"}));
  ASSERT_EQ(status.result.exit_code, 0) << status.result.err;
  EXPECT_TRUE(contains(status.result.out, "\"particles\": 1234")) << status.result.out;
  EXPECT_TRUE(contains(status.result.out, "\"discharged\": 56")) << status.result.out;
  EXPECT_TRUE(contains(status.result.out, "\"phases\": {\"relax\": 0.25}")) << status.result.out;
  // After a command the last state is the changed one.
  ASSERT_EQ(granctl(granctl_args("silo", domain::granctl_fake_state, 10, {"orifice", "close"})).result.exit_code, 0);
  const auto closed = granctl(granctl_args("silo", domain::granctl_fake_state, 10, {"--json", "state"}));
  EXPECT_TRUE(contains(closed.result.out, "\"orifice_open\": false")) << closed.result.out;
}

TEST(GranctlFake, BadLocalInputIsAUsageErrorWithoutDds) {
  const std::vector<std::vector<std::string>> bad{
      {"push", "--speed", "abc"}, {"push"},           {},
      {"orifice"},                {"orifice", "ajar"}, {"--timeout", "0", "state"},
      {"--timeout", "nan", "state"}, {"--unit", "silo/1", "state"}, {"--domain", "233", "state"},
      {"watch", "--field", "temperature"}, {"watch", "--frames", "0"}, {"--dds-config", "/nonexistent.toml", "state"},
      {"launch"}};
  for (const auto& args : bad) {
    const auto r = granctl(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.result.exit_code, 64) << joined << ": " << r.result.err;
    EXPECT_FALSE(r.result.err.empty()) << joined << ": says what is wrong";
    EXPECT_LT(r.seconds, 2.0) << joined << ": no DDS wait for bad input";
  }
  EXPECT_EQ(granctl({"--help"}).result.exit_code, 0);
  EXPECT_TRUE(contains(granctl({"push", "--help"}).result.out, "--speed"));
}

TEST(GranctlFake, BadDdsConfigIsAConfigError) {
  granflow::test::TempDir tmp;
  const std::string config = tmp.write("dds.toml", "[dds]\ninterfaces = [\"eth0\"]\n");
  const auto r = granctl({"--dds-config", config, "--domain", std::to_string(domain::granctl_fake_config), "state"});
  EXPECT_EQ(r.result.exit_code, 78) << r.result.err;
  EXPECT_TRUE(contains(r.result.err, "eth0")) << r.result.err;
}

TEST(GranctlFake, WatchPrintsHeatMapFrames) {
  FakeDaemon fake(domain::granctl_fake_watch, "silo");
  constexpr uint32_t nx = 12, ny = 2, nz = 10;
  fake.start_frames(test_frame("silo", nx, ny, nz));

  const auto colour = granctl(granctl_args("silo", domain::granctl_fake_watch, 10, {"watch", "--frames", "3", "--colors", "256"}));
  ASSERT_EQ(colour.result.exit_code, 0) << colour.result.err;
  const std::string& out = colour.result.out;
  EXPECT_EQ(count(out, "silo  t = "), 3) << "a status line per frame: " << out;
  EXPECT_TRUE(contains(out, "| ok  rtf 0.75  1234 in  56 out")) << out;
  EXPECT_TRUE(contains(out, "orifice open 6.5 d")) << out;
  EXPECT_TRUE(contains(out, "\x1b[38;5;")) << "256-colour foreground codes";
  EXPECT_TRUE(contains(out, "\x1b[48;5;")) << "256-colour background codes";
  // nz = 10 rows drawn as 5 text lines of upper-half blocks, nx = 12 columns each, in each of 3 frames.
  EXPECT_EQ(count(out, "\u2580"), 3 * 5 * int(nx)) << out;

  const auto truecolor = granctl(granctl_args("silo", domain::granctl_fake_watch, 10, {"watch", "--frames", "1", "--colors", "truecolor"}));
  EXPECT_TRUE(contains(truecolor.result.out, "\x1b[38;2;")) << truecolor.result.out;

  const auto plain = granctl(granctl_args("silo", domain::granctl_fake_watch, 10, {"watch", "--colors", "plain"}));
  ASSERT_EQ(plain.result.exit_code, 0);
  EXPECT_FALSE(contains(plain.result.out, "\x1b[")) << "plain: no escape codes";
  EXPECT_EQ(count(plain.result.out, "silo  t = "), 1) << "not a terminal, no --frames: one frame";
  // One line per row in plain mode, top row first: phi = 0.45 (k = 9) is '*' on the 0..0.7 ramp
  // " .:-=+*#%@", the bottom row phi = 0 is blank.
  EXPECT_TRUE(contains(plain.result.out, "\u2502************\u2502\n")) << plain.result.out;
  EXPECT_TRUE(contains(plain.result.out, "\u2502            \u2502\n\u2514")) << plain.result.out;

  // --json: one object per frame with the y-averaged slice, checked by an independent JSON reader.
  const auto json = granctl(granctl_args("silo", domain::granctl_fake_watch, 10, {"--json", "watch", "--field", "speed", "--frames", "2"}));
  ASSERT_EQ(json.result.exit_code, 0) << json.result.err;
  granflow::test::TempDir tmp;
  const std::string lines = tmp.write("watch.jsonl", json.result.out);
  const auto check = granflow::test::run_process({PYTHON3, "-c", R"(
import json, sys
frames = [json.loads(line) for line in open(sys.argv[1])]
assert len(frames) == 2, len(frames)
assert frames[1]["step"] > frames[0]["step"], (frames[0]["step"], frames[1]["step"])
f = frames[0]
assert f["field"] == "speed" and f["nx"] == 12 and f["nz"] == 10 and f["h"] == 2.5, f
assert all(v is None for v in f["slice"][0]), "phi = 0 row is empty for speed"
for k in range(1, 10):
    for i in range(12):
        assert abs(f["slice"][k][i] - 0.015 * (i + 1)) < 1e-6, (k, i, f["slice"][k][i])
assert abs(f["max"] - 0.18) < 1e-6 and f["scale_high"] == f["max"], f["max"]
)", lines});
  EXPECT_EQ(check.exit_code, 0) << check.err << json.result.out;
  fake.stop_frames();
}

TEST(GranctlFake, WatchDrawsThePlateWithItsOwnGlyph) {
  // The frame of WatchPrintsHeatMapFrames with the pushed plate under the
  // right third (columns 8..11) up to the top of row 1: solid 1 there, phi 0
  // (as the daemon publishes the plate's cells). Plain mode draws them '/',
  // never a ramp value; colour mode a grey shade glyph; --json marks them.
  FakeDaemon fake(domain::granctl_fake_plate, "silo");
  constexpr uint32_t nx = 12, ny = 2, nz = 10;
  granflow::FieldFrame frame = test_frame("silo", nx, ny, nz);
  frame.solid().assign(std::size_t(nx) * ny * nz, 0.0f);
  for (uint32_t k = 0; k < 2; ++k)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 8; i < nx; ++i) {
        const std::size_t c = (std::size_t(k) * ny + j) * nx + i;
        frame.solid()[c] = 1.0f;
        frame.phi()[c] = 0.0f;
      }
  fake.start_frames(frame);

  const auto plain = granctl(granctl_args("silo", domain::granctl_fake_plate, 10, {"watch", "--colors", "plain"}));
  ASSERT_EQ(plain.result.exit_code, 0) << plain.result.err;
  // Rows 0 and 1 (phi 0 and 0.05: blank on the ramp) with the plate's four cells, bottom row last.
  EXPECT_TRUE(contains(plain.result.out, "\u2502        ////\u2502\n\u2502        ////\u2502\n\u2514"))
      << plain.result.out;
  EXPECT_EQ(count(plain.result.out, "////"), 2) << plain.result.out;
  EXPECT_TRUE(contains(plain.result.out, "/ the pushed plate")) << plain.result.out;

  const auto colour = granctl(granctl_args("silo", domain::granctl_fake_plate, 10, {"watch", "--colors", "256"}));
  ASSERT_EQ(colour.result.exit_code, 0) << colour.result.err;
  // Rows 0 and 1 share the bottom text line: one shade glyph per plate column, and one in the key.
  EXPECT_EQ(count(colour.result.out, "\u2592"), 4 + 1) << colour.result.out;

  const auto json = granctl(granctl_args("silo", domain::granctl_fake_plate, 10, {"--json", "watch", "--field", "phi"}));
  ASSERT_EQ(json.result.exit_code, 0) << json.result.err;
  granflow::test::TempDir tmp;
  const auto check = granflow::test::run_process({PYTHON3, "-c", R"(
import json, sys
f = json.loads(open(sys.argv[1]).readline())
for k in range(10):
    for i in range(12):
        plate = k < 2 and i >= 8
        assert f["solid"][k][i] == (1 if plate else 0), (k, i, f["solid"][k][i])
        assert (f["slice"][k][i] is None) == plate, (k, i, f["slice"][k][i])
)", tmp.write("watch.jsonl", json.result.out)});
  EXPECT_EQ(check.exit_code, 0) << check.err << json.result.out;
  fake.stop_frames();
}

TEST(GranctlFake, TwoProcessesAtOnceEachGetTheirOwnAck) {
  FakeDaemon fake(domain::granctl_fake_concurrent, "silo", {.delay_ms = 100});
  granflow::test::TimedResult a, b;
  std::thread first([&] { a = granctl(granctl_args("silo", domain::granctl_fake_concurrent, 10, {"--json", "push", "--speed", "0.01"})); });
  std::thread second([&] { b = granctl(granctl_args("silo", domain::granctl_fake_concurrent, 10, {"--json", "push", "--speed", "0.02"})); });
  first.join();
  second.join();
  EXPECT_EQ(a.result.exit_code, 0) << a.result.out << a.result.err;
  EXPECT_EQ(b.result.exit_code, 0) << b.result.out << b.result.err;
  EXPECT_TRUE(contains(a.result.out, "\"push_speed\": 0.01")) << a.result.out;
  EXPECT_TRUE(contains(b.result.out, "\"push_speed\": 0.02")) << b.result.out;
  const auto received = fake.received();
  ASSERT_EQ(received.size(), 2u);
  EXPECT_NE(received[0].source(), received[1].source());
}

TEST(GranctlFake, SlowAnswerWithinTheTimeoutIsAccepted) {
  FakeDaemon fake(domain::granctl_fake_slow, "silo", {.delay_ms = 1500});
  const auto late = granctl(granctl_args("silo", domain::granctl_fake_slow, 1.0, {"reset"}));
  EXPECT_EQ(late.result.exit_code, 69) << "the answer comes after --timeout 1";
  const auto patient = granctl(granctl_args("silo", domain::granctl_fake_slow, 10, {"reset"}));
  EXPECT_EQ(patient.result.exit_code, 0) << patient.result.err;
  EXPECT_GE(patient.seconds, 1.4);
}

TEST(GranctlFake, KilledGranctlDoesNotStopTheNextOne) {
  FakeDaemon fake(domain::granctl_fake_killed, "silo", {.delay_ms = 800});
  ChildProcess victim({GRANCTL_BIN, "--unit", "silo", "--domain", std::to_string(domain::granctl_fake_killed),
                            "--timeout", "10", "pause"});
  for (int i = 0; i < 1000 && fake.received().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(fake.received().size(), 1u) << "the victim sent its command";
  victim.signal(SIGKILL);  // mid-wait: the fake is still composing its answer
  EXPECT_EQ(victim.wait_for(5), 128 + SIGKILL);
  const auto next = granctl(granctl_args("silo", domain::granctl_fake_killed, 10, {"resume"}));
  EXPECT_EQ(next.result.exit_code, 0) << next.result.err;
  EXPECT_EQ(fake.received().size(), 2u);
}

TEST(GranctlFake, WatchReceivesSeedSizedFrames) {
  // ~1.5 MB frames, the size of a seed-silo frame: granctl receives them over
  // UDP on loopback (it uses no shared memory).
  FakeDaemon fake(domain::granctl_fake_big_frames, "silo");
  constexpr uint32_t nx = 340, ny = 4, nz = 25;
  fake.start_frames(test_frame("silo", nx, ny, nz));
  const auto json = granctl(granctl_args("silo", domain::granctl_fake_big_frames, 10, {"--json", "watch", "--field", "pressure"}));
  ASSERT_EQ(json.result.exit_code, 0) << json.result.err;
  EXPECT_TRUE(contains(json.result.out, "\"nx\": 340, \"nz\": 25")) << json.result.out.substr(0, 300);
  EXPECT_TRUE(contains(json.result.out, "\"max\": 25,")) << "pressure -tr(stress)/3 = k + 1";
  const auto text = granctl(granctl_args("silo", domain::granctl_fake_big_frames, 10, {"watch", "--colors", "plain"}));
  ASSERT_EQ(text.result.exit_code, 0) << text.result.err;
  EXPECT_TRUE(contains(text.result.out, "(blocks of 4 x 4 cells averaged to fit)")) << "340 cells into 100 columns";
  fake.stop_frames();
}
