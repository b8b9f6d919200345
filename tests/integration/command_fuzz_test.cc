// The command path under attack (issue 13): a hostile flood of
// BoundaryCommands through real DDS to a running granflowd (a child process
// in this test's private network namespace), recording to HDF5. Random kinds
// (values outside the enum included); NaN, inf, huge, tiny and negative
// speeds and widths; empty, 10 kB, non-UTF-8 and control-character units and
// sources; seqs repeated, reordered, zero and wrapped past 2^64 - 1; one-off
// sources (more than the daemon's seq history holds); in bursts of 1,000.
// Asserts: the daemon never dies; every command gets exactly one ack; after
// every burst the BoundaryState is what the accepted commands alone make it,
// and so is every row of the recording's /state, whose /commands has each
// command's fate in ack order; the daemon's RSS after the flood is within 10 %
// of its RSS after the first burst; afterwards it still answers, steps,
// publishes Status and FieldFrames, and stops with exit 0 on SIGTERM.
//
// Count and time are bounded (environment): GRANFLOW_FUZZ_COMMANDS (default
// 1e5, the count: ~25 s), GRANFLOW_FUZZ_SECONDS (default 300: not sending everything within it
// fails), GRANFLOW_FUZZ_SEED (default 13), GRANFLOW_FUZZ_BURST (default 1000
// commands between two syncs), GRANFLOW_FUZZ_DAEMON_LOG (the daemon's
// --log-level, default info). The report (commands per second,
// RSS, rejections by reason) goes to stdout. The 1e5 run of docs/daemon.md:
//
//   GRANFLOW_FUZZ_COMMANDS=100000 GRANFLOW_FUZZ_SECONDS=900 deploy/netns-launch
//     build/tests/integration/granflow_command_fuzz_tests
#include <signal.h>

#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <regex>
#include <thread>

#include <fmt/format.h>

#include "dds/command_validation.hh"
#include "integration/daemon_client.hh"
#include "support/dds_domains.hh"
#include "support/h5_read.hh"
#include "support/temp_dir.hh"

namespace granflow::test {
namespace {

constexpr const char* kUnit = "fuzz";
/// Commands per burst (GRANFLOW_FUZZ_BURST; 1000 by default).
const size_t kBurst = static_cast<size_t>(std::max(1L, std::atol(std::getenv("GRANFLOW_FUZZ_BURST") ? std::getenv("GRANFLOW_FUZZ_BURST") : "1000")));

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::stol(v) : fallback;
}

/// Resident set size of `pid`, kB: VmRSS (now) or VmHWM (the peak) in /proc/PID/status.
long rss_kb(pid_t pid, const std::string& field = "VmRSS:") {
  std::ifstream in(fmt::format("/proc/{}/status", pid));
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(field.size()));
  return -1;
}

/// The boundary a BoundaryState (or a /state row) reports: what accepted commands change.
struct Boundary {
  bool orifice_open = false;
  double orifice_width = 0;
  double push_speed = 0;
  bool paused = false;
  bool operator==(const Boundary&) const = default;
};

std::string describe(const Boundary& b) {
  return fmt::format("orifice {} width {:g}, push {:g}, {}", b.orifice_open ? "open" : "closed", b.orifice_width,
                     b.push_speed, b.paused ? "paused" : "running");
}

Boundary boundary_of(const granflow::BoundaryState& s) {
  return {s.orifice_open(), s.orifice_width(), s.push_speed(), s.paused()};
}

/// The boundary after `c` was accepted, from `b` (`initial` is the scene's, for RESET).
Boundary apply(Boundary b, const granflow::BoundaryCommand& c, const Boundary& initial) {
  switch (c.kind()) {
    case granflow::ORIFICE_OPEN:
      b.orifice_open = true;
      if (c.orifice_width() > 0) b.orifice_width = c.orifice_width();
      break;
    case granflow::ORIFICE_CLOSE: b.orifice_open = false; break;
    case granflow::SET_PUSH_SPEED: b.push_speed = c.push_speed(); break;
    case granflow::PAUSE: b.paused = true; break;
    case granflow::RESUME: b.paused = false; break;
    case granflow::RESET: b = initial; break;
  }
  return b;
}

/// The hostile command stream: deterministic for a seed.
class Generator {
 public:
  explicit Generator(uint64_t seed) : rng_(seed) {
    for (int i = 0; i < 32; ++i) pool_.push_back({fmt::format("fuzz-op-{}", i), 0});
  }

  granflow::BoundaryCommand next() {
    granflow::BoundaryCommand c;
    c.unit(chance(0.92) ? kUnit : hostile_text());
    const double s = uniform();
    PoolSource* pooled = nullptr;
    if (s < 0.72) {
      pooled = &pool_[pick(pool_.size())];
      c.source(pooled->name);
    } else if (s < 0.82) {
      c.source(fmt::format("fuzz-once-{}", once_++));  // a source heard once: fills the seq history
    } else {
      c.source(hostile_text());
    }
    c.seq(pooled ? pooled_seq(*pooled) : any_seq());
    c.kind(kind());
    c.push_speed(number(1.0));
    c.orifice_width(number(30.0));
    return c;
  }

 private:
  struct PoolSource {
    std::string name;
    uint64_t last;  ///< highest seq sent so far
  };

  double uniform() { return std::uniform_real_distribution<double>(0, 1)(rng_); }
  bool chance(double p) { return uniform() < p; }
  size_t pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  std::string hostile_text() {
    switch (pick(9)) {
      case 0: return "";
      case 1: return std::string(10'000, 'x');
      case 2: return std::string("op\xff\xfe", 4);
      case 3: return std::string("op\0hidden", 9);
      case 4: return "op\n\r\t\x1b[31m";
      case 5: return "\xed\xa0\x80surrogate";
      case 6: return std::string(273, 'a');  // one byte over the limit
      case 7: return "silo";                 // another daemon's unit, a plausible source
      default: {
        std::string t(pick(300), '\0');
        for (char& ch : t) ch = static_cast<char>(pick(256));
        return t;
      }
    }
  }

  uint64_t pooled_seq(PoolSource& p) {
    constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
    const double s = uniform();
    uint64_t seq;
    if (s < 0.6) seq = p.last + 1;                                 // in order
    else if (s < 0.7) seq = p.last;                                // repeated
    else if (s < 0.8) seq = p.last + 1 + pick(5);                  // ahead: the ones between come later
    else if (s < 0.9) seq = p.last > 3 ? p.last - pick(3) : 1;     // behind: reordered
    else if (s < 0.93) seq = 0;
    else if (s < 0.95) seq = kMax - pick(2);                       // about to wrap...
    else if (s < 0.97) seq = p.last == kMax ? 1 : p.last + 1;      // ...and wrapped
    else seq = std::uniform_int_distribution<uint64_t>(0, kMax)(rng_);
    p.last = std::max(p.last, seq);
    if (p.last == kMax && chance(0.5)) p.last = 0;  // wrap: start again from 1 (the daemon refuses, it has seen 2^64 - 1)
    return seq;
  }

  uint64_t any_seq() { return chance(0.5) ? 1 + pick(10) : std::uniform_int_distribution<uint64_t>()(rng_); }

  granflow::CommandKind kind() {
    const double s = uniform();
    int k;
    if (s < 0.0002) k = granflow::RESET;  // a reset rebuilds the model: rare
    else if (s < 0.85) k = static_cast<int>(pick(5));  // ORIFICE_OPEN .. RESUME
    else {
      const int outside[] = {-1, 6, 7, 99, std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::min()};
      k = chance(0.5) ? outside[pick(6)] : static_cast<int>(std::uniform_int_distribution<uint32_t>()(rng_));
    }
    return static_cast<granflow::CommandKind>(k);
  }

  /// A speed or width: in [-scale, scale] (widths: [0, scale]) half the time, else hostile.
  double number(double scale) {
    if (chance(0.5)) return std::uniform_real_distribution<double>(-0.2 * scale, scale)(rng_);
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double hostile[] = {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::signaling_NaN(), inf, -inf,
                              std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::denorm_min(), -0.0, 1e9, -1e9, -1, 0};
    return hostile[pick(std::size(hostile))];
  }

  std::mt19937_64 rng_;
  std::vector<PoolSource> pool_;
  uint64_t once_ = 0;
};

/// The attacker's side: one participant with a command writer and ack,
/// state, status and fields readers; acks are taken on a thread of their own
/// (a full ack reader would hold the daemon's ack writer back).
class FuzzClient {
 public:
  explicit FuzzClient(int domain) : participant_(domain, "command_fuzzer", dds::TransportConfig{}, nullptr) {
    commands_ = participant_.create_writer(kUnit, dds::TopicKind::command);
    acks_ = participant_.create_reader(kUnit, dds::TopicKind::ack);
    state_ = participant_.create_reader(kUnit, dds::TopicKind::state);
    status_ = participant_.create_reader(kUnit, dds::TopicKind::status);
    fields_ = participant_.create_reader(kUnit, dds::TopicKind::fields);
    ack_thread_ = std::thread([this] { take_acks(); });
  }
  ~FuzzClient() {
    stop_ = true;
    ack_thread_.join();
  }

  bool wait_for_daemon(double seconds) { return wait_matched(commands_, acks_, seconds); }

  /// Writes `c` (retrying while the writer's history is full); false if it never went.
  bool send(const granflow::BoundaryCommand& c) {
    for (int attempt = 0; attempt < 100; ++attempt)
      if (commands_->write(const_cast<granflow::BoundaryCommand*>(&c))) return true;
    return false;
  }

  /// Waits until `n` acks have arrived in all (false on timeout).
  bool wait_acks(size_t n, double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
      if (acks_taken() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return acks_taken() >= n;
  }
  size_t acks_taken() {
    std::lock_guard lock(mutex_);
    return acks_seen_.size();
  }
  /// The acks from index `from` on, in arrival order.
  std::vector<granflow::CommandAck> acks_since(size_t from) {
    std::lock_guard lock(mutex_);
    return {acks_seen_.begin() + static_cast<long>(std::min(from, acks_seen_.size())), acks_seen_.end()};
  }

  fdds::DataReader* state() { return state_; }
  fdds::DataReader* status() { return status_; }
  fdds::DataReader* fields() { return fields_; }

 private:
  void take_acks() {
    granflow::CommandAck ack;
    fdds::SampleInfo info;
    while (!stop_) {
      acks_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50'000'000));
      while (acks_->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard lock(mutex_);
        acks_seen_.push_back(ack);
      }
    }
  }

  dds::Participant participant_;
  fdds::DataWriter* commands_ = nullptr;
  fdds::DataReader *acks_ = nullptr, *state_ = nullptr, *status_ = nullptr, *fields_ = nullptr;
  std::mutex mutex_;
  std::vector<granflow::CommandAck> acks_seen_;
  std::atomic<bool> stop_{false};
  std::thread ack_thread_;
};

/// A reason with its particulars (numbers, quoted text) taken out: its rule.
std::string reason_rule(const std::string& reason) {
  static const std::regex quoted("'[^']*'"), number("-?[0-9][0-9.e+-]*|-?nan|-?inf");
  return std::regex_replace(std::regex_replace(reason, quoted, "'…'"), number, "N");
}

/// A command's (source, seq) as the daemon gets it: a CDR string ends at its
/// first NUL byte (Fast CDR writes strlen bytes), so "op\0hidden" arrives as "op".
using Key = std::pair<std::string, uint64_t>;
Key key_of(const granflow::BoundaryCommand& c) { return {c.source().substr(0, c.source().find('\0')), c.seq()}; }

TEST(CommandFuzz, AHostileFloodIsAnsweredOneAckEachAndChangesOnlyWhatItMay) {
  const long count = env_long("GRANFLOW_FUZZ_COMMANDS", 100000);
  const double time_limit = static_cast<double>(env_long("GRANFLOW_FUZZ_SECONDS", 300));
  const uint64_t seed = static_cast<uint64_t>(env_long("GRANFLOW_FUZZ_SEED", 13));
  TempDir tmp;
  const std::string recording = tmp.path() + "/fuzz.h5";
  // silo_small (continuum) with a pushed plate beside the slot, so every rule has something to judge.
  auto daemon = start_daemon(dds_domain::daemon_fuzz, kUnit, "config/tests/silo_small.toml",
                             {"--set", "push.x_min=20", "--set", "push.x_max=26", "--set", "push.z_max=3", "--pace",
                              "realtime", "--bead-diameter", "0.01", "--status-hz", "5", "--fields-hz", "5",
                              "--record", recording, "--log-level", std::getenv("GRANFLOW_FUZZ_DAEMON_LOG") ? std::getenv("GRANFLOW_FUZZ_DAEMON_LOG") : "info"});
  FuzzClient client(dds_domain::daemon_fuzz);
  ASSERT_TRUE(client.wait_for_daemon(60)) << daemon->err();
  const auto first_state = wait_sample<granflow::BoundaryState>(client.state(), 30, [](const auto&) { return true; });
  ASSERT_TRUE(first_state) << daemon->err();
  const Boundary initial = boundary_of(*first_state);

  Generator generator(seed);
  std::map<Key, std::deque<granflow::BoundaryCommand>> unanswered;
  Boundary predicted = initial;
  std::vector<std::pair<Boundary, Key>> accepted_history;  // after each accepted command
  std::map<std::string, long> rejections;                  // by rule
  std::map<std::string, long> accepted_by_kind;
  long sent = 0, accepted = 0, rejected = 0, extra_acks = 0, syncs = 0;
  size_t acks_used = 0;
  long rss_before = -1;
  std::vector<long> rss_trace;  // kB, every tenth of the flood
  double flood_seconds = 0;

  // Takes the acks that arrived, in order: each answers the oldest unanswered command of its key.
  const auto settle_acks = [&] {
    for (const granflow::CommandAck& a : client.acks_since(acks_used)) {
      ++acks_used;
      auto it = unanswered.find({a.source(), a.seq()});
      if (it == unanswered.end() || it->second.empty()) {
        ++extra_acks;
        continue;
      }
      const granflow::BoundaryCommand c = it->second.front();
      it->second.pop_front();
      if (it->second.empty()) unanswered.erase(it);
      if (a.source() == "fuzz-sync") continue;
      if (a.accepted()) {
        ++accepted;
        ++accepted_by_kind[dds::kind_name(c.kind())];
        predicted = apply(predicted, c, initial);
        accepted_history.push_back({predicted, key_of(c)});
        EXPECT_EQ(a.reason(), "");
      } else {
        ++rejected;
        ++rejections[reason_rule(a.reason())];
        EXPECT_FALSE(a.reason().empty());
        EXPECT_LT(a.reason().size(), 600u) << "a reason quotes at most the start of a long text";
      }
    }
  };
  // Sends a command that is rejected (a foreign unit) and waits for its ack
  // and for the BoundaryState that carries it: everything before is applied.
  const auto sync = [&](const char* when) {
    granflow::BoundaryCommand c;
    c.unit("not-fuzz");
    c.source("fuzz-sync");
    c.seq(static_cast<uint64_t>(++syncs));
    c.kind(granflow::PAUSE);
    unanswered[{c.source(), c.seq()}].push_back(c);
    ASSERT_TRUE(client.send(c));
    ++sent;
    ASSERT_TRUE(client.wait_acks(static_cast<size_t>(sent), 60))
        << when << ": " << sent - static_cast<long>(client.acks_taken()) << " commands unanswered; daemon "
        << (daemon->running() ? "running" : "dead") << "\n" << daemon->err().substr(0, 4000);
    settle_acks();
    const auto state = wait_sample<granflow::BoundaryState>(client.state(), 30, [&](const auto& s) {
      return s.last_rejected_source() == "fuzz-sync" && s.last_rejected_seq() == c.seq();
    });
    ASSERT_TRUE(state) << when;
    EXPECT_TRUE(boundary_of(*state) == predicted) << when << ": rejected commands changed the boundary: "
                                                  << describe(boundary_of(*state)) << ", predicted "
                                                  << describe(predicted);
  };

  const auto started = Clock::now();
  while (sent < count) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    ASSERT_LT(elapsed, time_limit) << "sent only " << sent << " of " << count << " commands within "
                                   << time_limit << " s (GRANFLOW_FUZZ_SECONDS)";
    const auto burst_start = Clock::now();
    for (size_t i = 0; i < kBurst && sent < count; ++i) {
      const granflow::BoundaryCommand c = generator.next();
      unanswered[key_of(c)].push_back(c);
      ASSERT_TRUE(client.send(c)) << "command " << sent << " not written";
      ++sent;
    }
    ASSERT_NO_FATAL_FAILURE(sync(fmt::format("after command {}", sent).c_str()));
    flood_seconds += std::chrono::duration<double>(Clock::now() - burst_start).count();
    ASSERT_TRUE(daemon->running()) << daemon->err().substr(0, 4000);
    if (rss_before < 0) rss_before = rss_kb(daemon->pid());  // after the first burst: buffers at their size
    if (sent % (count / 10 + 1) < static_cast<long>(kBurst) + syncs) rss_trace.push_back(rss_kb(daemon->pid()));
  }
  const long rss_after = rss_kb(daemon->pid()), rss_peak = rss_kb(daemon->pid(), "VmHWM:");
  std::this_thread::sleep_for(std::chrono::seconds(1));  // a second ack for anything would arrive by now
  settle_acks();
  EXPECT_EQ(extra_acks, 0) << "acks for no command, or a second ack for one";
  EXPECT_TRUE(unanswered.empty()) << unanswered.size() << " (source, seq) keys unanswered";
  EXPECT_LE(rss_after, rss_before * 11 / 10) << "RSS grew by more than 10 %";

  // Afterwards: answers, steps, publishes Status and fields.
  granflow::BoundaryCommand reset;
  reset.unit(kUnit);
  reset.source("fuzz-after");
  reset.seq(1);
  reset.kind(granflow::RESET);  // whatever the flood left (paused, closed, failed): the scene again
  granflow::BoundaryCommand open = reset;
  open.seq(2);
  open.kind(granflow::ORIFICE_OPEN);
  open.orifice_width(0);
  for (const auto& c : {reset, open}) {
    unanswered[{c.source(), c.seq()}].push_back(c);
    ASSERT_TRUE(client.send(c));
    ++sent;
  }
  ASSERT_TRUE(client.wait_acks(static_cast<size_t>(sent), 60));
  const size_t accepted_before = static_cast<size_t>(accepted);
  settle_acks();
  EXPECT_EQ(static_cast<size_t>(accepted), accepted_before + 2) << "reset and open after the flood accepted";
  // Statuses from before the reset may still be in flight: the ones after 0.5 s are the restarted model's.
  wait_sample<granflow::Status>(client.status(), 0.5, [](const auto&) { return false; });
  const auto s1 = wait_sample<granflow::Status>(client.status(), 10, [](const auto& s) {
    return s.health() == "ok" || s.health() == "lagging";  // lagging: a loaded machine
  });
  ASSERT_TRUE(s1) << "running after the reset";
  const auto s2 = wait_sample<granflow::Status>(client.status(), 10,
                                                [&](const auto& s) { return s.sim_time() > s1->sim_time() + 0.5; });
  EXPECT_TRUE(s2) << "still stepping";
  EXPECT_TRUE(wait_sample<granflow::FieldFrame>(client.fields(), 10, [](const auto&) { return true; }))
      << "still publishing fields";

  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_for(20), 0) << daemon->err().substr(0, 4000);

  // The recording: every command's fate in ack order (sources cut to the
  // 64-byte column), and every /state row what the accepted commands before it made.
  std::vector<std::string> files;
  for (int part = 0;; ++part) {
    const std::string f = part == 0 ? recording : fmt::format("{}/fuzz-{:03}.h5", tmp.path(), part);
    if (!std::filesystem::exists(f)) break;
    files.push_back(f);
  }
  ASSERT_FALSE(files.empty());
  const std::vector<granflow::CommandAck> acks = client.acks_since(0);
  size_t row = 0;  // over /commands rows of all files = over the acks
  Boundary replayed = initial;
  size_t replay_accepted = 0, state_rows = 0;
  for (const std::string& f : files) {
    H5::H5File file(f, H5F_ACC_RDONLY);
    H5::DataSet commands = file.openDataSet("/commands");
    const auto seq = member<uint64_t>(commands, "seq", H5::PredType::NATIVE_UINT64);
    const auto ok = member<uint8_t>(commands, "accepted", H5::PredType::NATIVE_UINT8);
    const auto source = text_member(commands, "source", 64);
    const auto command_wall = member<double>(commands, "wall_time", H5::PredType::NATIVE_DOUBLE);
    H5::DataSet states = file.openDataSet("/state");
    const auto state_wall = member<double>(states, "wall_time", H5::PredType::NATIVE_DOUBLE);
    const auto open_col = member<uint8_t>(states, "orifice_open", H5::PredType::NATIVE_UINT8);
    const auto width_col = member<double>(states, "orifice_width", H5::PredType::NATIVE_DOUBLE);
    const auto push_col = member<double>(states, "push_speed", H5::PredType::NATIVE_DOUBLE);
    const auto paused_col = member<uint8_t>(states, "paused", H5::PredType::NATIVE_UINT8);
    size_t c = 0;
    // The command rows up to wall time `until`, checked against the acks; the accepted ones replayed.
    const auto commands_until = [&](double until) {
      for (; c < seq.size() && command_wall[c] <= until; ++c, ++row) {
        ASSERT_LT(row, acks.size()) << f << ": more /commands rows than acks";
        const granflow::CommandAck& a = acks[row];
        ASSERT_EQ(seq[c], a.seq()) << f << " /commands row " << c;
        ASSERT_EQ(source[c], a.source().substr(0, source[c].size())) << f << " /commands row " << c;
        ASSERT_EQ(ok[c] == 1, a.accepted()) << f << " /commands row " << c;
        if (a.accepted()) {
          ASSERT_LT(replay_accepted, accepted_history.size());
          replayed = accepted_history[replay_accepted++].first;
        }
      }
    };
    for (size_t s = 0; s < state_wall.size(); ++s) {
      ASSERT_NO_FATAL_FAILURE(commands_until(state_wall[s]));
      const Boundary recorded{open_col[s] == 1, width_col[s], push_col[s], paused_col[s] == 1};
      ASSERT_TRUE(recorded == replayed) << f << " /state row " << s << ": " << describe(recorded) << ", predicted "
                                        << describe(replayed);
      ++state_rows;
    }
    ASSERT_NO_FATAL_FAILURE(commands_until(std::numeric_limits<double>::infinity()));
  }
  EXPECT_EQ(row, acks.size()) << "/commands rows, all files";
  EXPECT_EQ(replay_accepted, accepted_history.size());
  EXPECT_GT(state_rows, static_cast<size_t>(syncs)) << "a /state row at least per batch";

  const double per_second = static_cast<double>(sent) / flood_seconds;
  std::cout << fmt::format(
                   "fuzz report: {} commands (seed {}) in {:.1f} s of flood: {:.0f} commands/s; accepted {}, "
                   "rejected {}; daemon RSS {} kB after the first burst, {} kB after the flood ({:+.1f} %), peak {} kB\n",
                   sent, seed, flood_seconds, per_second, accepted, rejected, rss_before, rss_after,
                   100.0 * static_cast<double>(rss_after - rss_before) / static_cast<double>(rss_before), rss_peak)
            << "accepted by kind:";
  for (const auto& [kind, n] : accepted_by_kind) std::cout << fmt::format(" {} {}", kind, n);
  std::cout << "\nRSS during the flood, kB:";
  for (long kb : rss_trace) std::cout << " " << kb;
  std::cout << "\nrejections by reason:\n";
  std::vector<std::pair<long, std::string>> by_count;
  for (const auto& [rule, n] : rejections) by_count.push_back({n, rule});
  std::sort(by_count.rbegin(), by_count.rend());
  for (const auto& [n, rule] : by_count) std::cout << fmt::format("  {:7d}  {}\n", n, rule);
}

}  // namespace
}  // namespace granflow::test
