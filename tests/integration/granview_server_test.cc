// granview's HTTP side, with granview as a real child process (this binary
// runs in a private network namespace, deploy/netns-launch) and an HTTP
// client (cpp-httplib) in the test: hostile requests get the right 4xx and
// granview keeps serving; --read-only refuses commands; against an in-test
// fake daemon, frames reach a stream at most --max-fps a second, a stream
// that never reads does not slow another one, and a command comes back with
// the daemon's ack. One DDS domain per case (tests/support/dds_domains.hh).
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <mutex>
#include <regex>
#include <thread>

#include "dds/participant.hh"
#include "granflow.h"
#include "support/child_process.hh"
#include "support/dds_domains.hh"

namespace fdds = eprosima::fastdds::dds;
using granflow::dds::Participant;
using granflow::dds::TopicKind;
using granflow::test::ChildProcess;
namespace domain = granflow::test::dds_domain;
using Clock = std::chrono::steady_clock;

namespace {

/// granview on `dds_domain` serving a free loopback port, with its port.
struct Granview {
  std::unique_ptr<ChildProcess> process;
  int port = 0;
};

Granview start_granview(int dds_domain, std::vector<std::string> extra) {
  std::vector<std::string> argv{GRANVIEW_BIN, "--domain", std::to_string(dds_domain), "--listen", "127.0.0.1:0"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Granview g;
  g.process = std::make_unique<ChildProcess>(argv);
  const std::regex serving(R"(serving http://127\.0\.0\.1:(\d+)/)");
  for (int i = 0; i < 300 && g.port == 0; ++i) {  // up to 15 s on a loaded machine
    std::smatch m;
    const std::string out = g.process->out();
    if (std::regex_search(out, m, serving)) g.port = std::stoi(m[1]);
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!g.process->running()) break;
  }
  EXPECT_GT(g.port, 0) << "granview did not start: " << g.process->err();
  return g;
}

httplib::Client client(const Granview& g) {
  httplib::Client c("127.0.0.1", g.port);
  c.set_read_timeout(20, 0);
  c.set_connection_timeout(5, 0);
  return c;
}

int status_of(const httplib::Result& r) { return r ? r->status : -1; }

const httplib::Headers json_type{{"Content-Type", "application/json"}};

void stop(Granview& g) {
  g.process->signal(SIGTERM);
  EXPECT_EQ(g.process->wait_for(10), 0) << g.process->err();
}

/// A stand-in for granflowd on `unit`: publishes FieldFrames of nx x 1 x nz
/// cells at `hz` (a value that changes each frame), and accepts every command
/// except SET_PUSH_SPEED beyond |1| (rejected with a reason).
class FakeDaemon : public fdds::DataReaderListener {
 public:
  FakeDaemon(int domain, const std::string& unit, std::size_t nx, std::size_t nz, double hz)
      : unit_(unit), participant_(domain, "fake_granflowd", {}) {
    acks_ = participant_.create_writer(unit_, TopicKind::ack);
    fields_ = participant_.create_writer(unit_, TopicKind::fields);
    commands_ = participant_.create_reader(unit_, TopicKind::command, this);
    frames_thread_ = std::thread([=, this] {
      granflow::FieldFrame f;
      f.unit(unit_);
      f.nx(nx);
      f.ny(1);
      f.nz(nz);
      f.h(2.5);
      f.hy(2.5);
      const std::size_t cells = nx * nz;
      f.phi().assign(cells, 0.6f);
      f.velocity().assign(3 * cells, 0.f);
      f.stress().assign(6 * cells, -1.f);
      f.surface().assign(cells, -1.f);
      for (std::uint64_t step = 1; !stopping_; ++step) {
        f.step(step);
        f.sim_time(0.01 * double(step));
        for (std::size_t c = 0; c < cells; ++c) f.velocity()[3 * c + 2] = float(std::sin(0.1 * double(step + c)));
        fields_->write(&f);
        ++written_;
        std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / hz));
      }
    });
  }
  ~FakeDaemon() override {
    stopping_ = true;
    frames_thread_.join();
    participant_.delete_reader(commands_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    granflow::BoundaryCommand command;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      granflow::CommandAck ack;
      ack.unit(unit_);
      ack.source(command.source());
      ack.seq(command.seq());
      const bool too_fast = command.kind() == granflow::SET_PUSH_SPEED && std::abs(command.push_speed()) > 1;
      ack.accepted(!too_fast);
      ack.reason(too_fast ? "push speed outside [-1, 1] sqrt(g d)" : "");
      ack.sim_time_applied(1.5);
      {
        std::lock_guard lock(mutex_);
        last_source_ = command.source();
      }
      acks_->write(&ack);
    }
  }
  std::uint64_t written() const { return written_; }
  std::string last_source() const {
    std::lock_guard lock(mutex_);
    return last_source_;
  }

 private:
  std::string unit_;
  Participant participant_;
  fdds::DataWriter* acks_ = nullptr;
  fdds::DataWriter* fields_ = nullptr;
  fdds::DataReader* commands_ = nullptr;
  std::thread frames_thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> written_{0};
  mutable std::mutex mutex_;
  std::string last_source_;
};

/// Reads /api/events for `seconds`, counting "event: frame" lines.
struct StreamCount {
  int frames = 0;
  int units_events = 0;
};
StreamCount count_stream(const Granview& g, double seconds) {
  StreamCount count;
  std::string pending;
  httplib::Client c("127.0.0.1", g.port);
  c.set_read_timeout(5, 0);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  c.Get("/api/events", [&](const char* data, std::size_t size) {
    pending.append(data, size);
    for (std::size_t at; (at = pending.find("\n\n")) != std::string::npos; pending.erase(0, at + 2)) {
      const std::string event = pending.substr(0, at);
      if (event.rfind("event: frame", 0) == 0) ++count.frames;
      if (event.rfind("event: units", 0) == 0) ++count.units_events;
    }
    return Clock::now() < end;
  });
  return count;
}

}  // namespace

TEST(GranviewServer, HostileRequestsGet4xxAndGranviewKeepsServing) {
  auto g = start_granview(domain::granview_hostile, {"--units", "silo", "--command-timeout", "1"});
  ASSERT_GT(g.port, 0);
  auto c = client(g);

  // The page and its files, embedded.
  const auto page = c.Get("/");
  ASSERT_EQ(status_of(page), 200);
  EXPECT_NE(page->body.find("/granview.js"), std::string::npos);
  EXPECT_EQ(status_of(c.Get("/granview.js")), 200);
  EXPECT_EQ(status_of(c.Get("/granview.css")), 200);
  const auto config = c.Get("/api/config");
  ASSERT_EQ(status_of(config), 200);
  EXPECT_NE(config->body.find("\"read_only\": false"), std::string::npos) << config->body;

  // Unknown paths and units, wrong methods.
  EXPECT_EQ(status_of(c.Get("/nope")), 404);
  EXPECT_EQ(status_of(c.Get("/api/units/nope/state")), 404);
  EXPECT_EQ(status_of(c.Get("/api/units/../../etc/passwd")), 404);
  EXPECT_EQ(status_of(c.Get("/api/units/silo/state")), 503) << "no daemon: no state yet";
  EXPECT_EQ(status_of(c.Post("/api/units/nope/command", json_type, R"({"kind": "pause"})", "application/json")), 404);
  EXPECT_EQ(status_of(c.Get("/api/units/silo/command")), 405);
  EXPECT_EQ(status_of(c.Post("/api/config", "{}", "application/json")), 405);
  EXPECT_EQ(status_of(c.Delete("/")), 405);
  EXPECT_EQ(status_of(c.Put("/api/units/silo/command", "{}", "application/json")), 405);

  // Malformed bodies.
  const auto post = [&](const std::string& body, const std::string& type = "application/json") {
    return status_of(c.Post("/api/units/silo/command", body, type.c_str()));
  };
  EXPECT_EQ(post("{kind: "), 400);
  EXPECT_EQ(post(""), 400);
  EXPECT_EQ(post("[1, 2]"), 400);
  EXPECT_EQ(post(R"({"kind": 7})"), 400);
  EXPECT_EQ(post(R"({"kind": "fly"})"), 400);
  EXPECT_EQ(post(R"({"kind": "push"})"), 400) << "push needs a speed";
  EXPECT_EQ(post(R"({"kind": "push", "speed": "fast"})"), 400);
  EXPECT_EQ(post(R"({"kind": "push", "speed": 1e999})"), 400);
  EXPECT_EQ(post(R"({"kind": "orifice_close", "width": 3})"), 400) << "unknown key for the kind";
  EXPECT_EQ(post(std::string("{\"kind\": \"pause\"\xff\xfe}")), 400);
  EXPECT_EQ(post(R"({"kind": "pause"})", "text/plain"), 415);
  EXPECT_EQ(post(std::string(100 * 1024, '{')), 413);
  EXPECT_EQ(post("{\"kind\": \"push\", \"speed\": " + std::string(70000, '1') + "}"), 413);

  // Another origin, another Host name (DNS rebinding).
  httplib::Headers foreign{{"Origin", "http://evil.example"}};
  EXPECT_EQ(status_of(c.Post("/api/units/silo/command", foreign, R"({"kind": "pause"})", "application/json")), 403);
  httplib::Headers rebound{{"Host", "evil.example:" + std::to_string(g.port)}};
  EXPECT_EQ(status_of(c.Get("/api/config", rebound)), 403);

  // A valid command with no daemon: no answer within --command-timeout (504, after ~1 s).
  const auto t0 = Clock::now();
  const auto absent = c.Post("/api/units/silo/command", R"({"kind": "pause"})", "application/json");
  ASSERT_EQ(status_of(absent), 504);
  EXPECT_NE(absent->body.find("\"result\": \"no_daemon\""), std::string::npos) << absent->body;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);

  // Not HTTP at all, then a connection closed halfway through its headers.
  for (const std::string& junk : {std::string("\x16\x03\x01\x02\x01garbage\r\n\r\n"), std::string("GET / HT")}) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(g.port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    ASSERT_EQ(write(fd, junk.data(), junk.size()), static_cast<ssize_t>(junk.size()));
    close(fd);
  }

  // Still serving, still the same process.
  EXPECT_EQ(status_of(c.Get("/api/config")), 200);
  EXPECT_TRUE(g.process->running());
  stop(g);
}

TEST(GranviewServer, ReadOnlyRefusesCommands) {
  auto g = start_granview(domain::granview_read_only, {"--units", "silo", "--read-only"});
  ASSERT_GT(g.port, 0);
  auto c = client(g);
  const auto config = c.Get("/api/config");
  ASSERT_EQ(status_of(config), 200);
  EXPECT_NE(config->body.find("\"read_only\": true"), std::string::npos) << config->body;
  const auto forged = c.Post("/api/units/silo/command", R"({"kind": "orifice_close"})", "application/json");
  ASSERT_EQ(status_of(forged), 403);
  EXPECT_NE(forged->body.find("read-only"), std::string::npos) << forged->body;
  EXPECT_EQ(status_of(c.Get("/api/config")), 200);
  stop(g);
}

TEST(GranviewServer, FramesAreDecimatedAndAStalledBrowserSlowsNoOne) {
  const int d = domain::granview_fake_frames;
  // 100 x 100 cells: each frame event is ~215 kB of base64, so a stream
  // that never reads fills its socket buffers (4 MB at most) within 2-3 s.
  FakeDaemon daemon(d, "silo", 100, 100, 30);
  auto g = start_granview(d, {"--units", "silo", "--max-fps", "10"});
  ASSERT_GT(g.port, 0);

  // A browser that connects and then never reads.
  const int stalled = socket(AF_INET, SOCK_STREAM, 0);
  const int small = 4096;
  setsockopt(stalled, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(g.port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(stalled, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string request = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(g.port) + "\r\n\r\n";
  ASSERT_EQ(write(stalled, request.data(), request.size()), static_cast<ssize_t>(request.size()));

  std::this_thread::sleep_for(std::chrono::seconds(3));  // frames flow, the stalled stream fills up
  const auto written0 = daemon.written();
  const double seconds = 4;
  const StreamCount count = count_stream(g, seconds);
  const auto written = daemon.written() - written0;
  std::printf("[decimation] fake daemon wrote %llu frames in ~%.0f s; the reading stream got %d (--max-fps 10)\n",
              static_cast<unsigned long long>(written), seconds, count.frames);
  EXPECT_GT(written, 60u) << "the fake daemon publishes at ~30 Hz";
  EXPECT_GE(count.units_events, 1);
  EXPECT_GE(count.frames, 12) << "frames keep coming next to a stalled stream";
  EXPECT_LE(count.frames, 10 * seconds + 2) << "at most --max-fps frames a second";
  close(stalled);
  EXPECT_TRUE(g.process->running());
  stop(g);
}

TEST(GranviewServer, CommandsComeBackWithTheDaemonsAck) {
  const int d = domain::granview_fake_commands;
  FakeDaemon daemon(d, "silo", 10, 10, 5);
  auto g = start_granview(d, {"--units", "silo", "--command-timeout", "10"});
  ASSERT_GT(g.port, 0);
  auto c = client(g);
  const auto accepted = c.Post("/api/units/silo/command", R"({"kind": "orifice_open", "width": 4})", "application/json");
  ASSERT_EQ(status_of(accepted), 200) << (accepted ? accepted->body : "no answer");
  EXPECT_NE(accepted->body.find("\"result\": \"accepted\""), std::string::npos) << accepted->body;
  EXPECT_EQ(daemon.last_source().rfind("granview@", 0), 0u) << daemon.last_source();
  const auto rejected = c.Post("/api/units/silo/command", R"({"kind": "push", "speed": 5})", "application/json");
  ASSERT_EQ(status_of(rejected), 200);
  EXPECT_NE(rejected->body.find("\"result\": \"rejected\""), std::string::npos) << rejected->body;
  EXPECT_NE(rejected->body.find("push speed outside [-1, 1]"), std::string::npos) << rejected->body;
  stop(g);
}

TEST(GranviewServer, AllFindsTheUnitsOnTheDomain) {
  const int d = domain::granview_all;
  Participant daemons(d, "fake_daemons", {});
  granflow::Status status;
  status.health("ok");
  for (const char* unit : {"east", "west"}) {
    status.unit(unit);
    daemons.create_writer(unit, TopicKind::status)->write(&status);
  }
  daemons.create_writer("notaunit", TopicKind::fields);  // fields only: not a daemon
  auto g = start_granview(d, {"--all"});
  ASSERT_GT(g.port, 0);
  auto c = client(g);
  std::string units;
  for (int i = 0; i < 200; ++i) {  // up to 10 s
    const auto r = c.Get("/api/config");
    units = r ? r->body : "";
    if (units.find("\"east\"") != std::string::npos && units.find("\"west\"") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_NE(units.find("\"units\": [\"east\",\"west\"]"), std::string::npos) << units;
  int served = 0;  // its reader matches, then gets the transient-local Status
  for (int i = 0; i < 200 && served != 200; ++i) {
    served = status_of(c.Get("/api/units/east/status"));
    if (served != 200) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(served, 200) << "the discovered unit's Status is served";
  stop(g);
}
