// DaemonClient: an in-test C++ client of granflowd (what granctl does, without
// its CLI): one participant with a command writer, ack/state/status/fields
// readers of one unit; sends commands and waits for their acks, waits for
// samples that satisfy a condition. Plus start_daemon(), which runs
// build/bin/granflowd as a child process (the test binary already runs in a
// private network namespace, so the daemon does too).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hh"
#include "granflow.h"
#include "support/child_process.hh"

namespace granflow::test {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

/// granflowd on `scene` (a path relative to the source tree) for `unit` on
/// `domain`, with `extra` arguments and `env` ("NAME=value") in its environment.
inline std::unique_ptr<ChildProcess> start_daemon(int domain, const std::string& unit, const std::string& scene,
                                                  const std::vector<std::string>& extra = {},
                                                  const std::vector<std::string>& env = {}) {
  std::vector<std::string> argv{GRANFLOWD_BIN, "--scene", std::string(GRANFLOW_SOURCE_DIR) + "/" + scene,
                                "--unit", unit, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(argv, env);
}

/// Takes every valid sample of `reader`, the last one into `last`; true if any.
template <class T>
bool take_all(fdds::DataReader* reader, T& last) {
  T sample;
  fdds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) last = sample, any = true;
  return any;
}

/// Waits up to `seconds` for a sample of `reader` for which `ok` holds.
template <class T>
std::optional<T> wait_sample(fdds::DataReader* reader, double seconds, const std::function<bool(const T&)>& ok) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  T sample;
  fdds::SampleInfo info;
  while (Clock::now() < deadline) {
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000));
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && ok(sample)) return sample;
  }
  return std::nullopt;
}

/// Waits up to `seconds` until `commands` has a matched reader and `acks` a matched writer (the daemon's).
inline bool wait_matched(fdds::DataWriter* commands, fdds::DataReader* acks, double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < deadline) {
    fdds::PublicationMatchedStatus pub{};
    fdds::SubscriptionMatchedStatus sub{};
    commands->get_publication_matched_status(pub);
    acks->get_subscription_matched_status(sub);
    if (pub.current_count > 0 && sub.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class DaemonClient {
 public:
  DaemonClient(int domain, const std::string& unit, const std::string& source = "",
               const dds::TransportConfig& transport = dds::TransportConfig{})
      : unit_(unit),
        source_(source.empty() ? "test@" + std::to_string(getpid()) + ":" + unit : source),
        participant_(domain, "daemon_test_client", transport) {
    commands_ = participant_.create_writer(unit, dds::TopicKind::command);
    acks_ = participant_.create_reader(unit, dds::TopicKind::ack);
    state_ = participant_.create_reader(unit, dds::TopicKind::state);
    status_ = participant_.create_reader(unit, dds::TopicKind::status);
  }

  /// Waits until the daemon's command reader and ack writer are matched.
  bool wait_for_daemon(double seconds = 60) { return wait_matched(commands_, acks_, seconds); }

  /// A command for this client's unit with the next seq.
  granflow::BoundaryCommand command(granflow::CommandKind kind) {
    granflow::BoundaryCommand c;
    c.unit(unit_);
    c.source(source_);
    c.seq(++seq_);
    c.kind(kind);
    return c;
  }

  /// Sends `c` and waits for its ack (nullopt if none within `seconds`).
  std::optional<granflow::CommandAck> send(const granflow::BoundaryCommand& c, double seconds = 20) {
    if (!commands_->write(const_cast<granflow::BoundaryCommand*>(&c))) return std::nullopt;
    return wait_sample<granflow::CommandAck>(acks_, seconds, [&](const granflow::CommandAck& a) {
      return a.source() == c.source() && a.seq() == c.seq();
    });
  }

  std::optional<granflow::Status> wait_status(double seconds,
                                              const std::function<bool(const granflow::Status&)>& ok =
                                                  [](const granflow::Status&) { return true; }) {
    return wait_sample<granflow::Status>(status_, seconds, ok);
  }
  std::optional<granflow::BoundaryState> wait_state(double seconds,
                                                    const std::function<bool(const granflow::BoundaryState&)>& ok =
                                                        [](const granflow::BoundaryState&) { return true; }) {
    return wait_sample<granflow::BoundaryState>(state_, seconds, ok);
  }

  /// The newest BoundaryState after the daemon has answered seq `after_seq`
  /// (state is published after each batch of commands).
  std::optional<granflow::BoundaryState> state_after(uint64_t last_seq, double seconds = 10) {
    return wait_state(seconds, [&](const granflow::BoundaryState& s) {
      return (s.last_accepted_source() == source_ && s.last_accepted_seq() >= last_seq) ||
             (s.last_rejected_source() == source_ && s.last_rejected_seq() >= last_seq);
    });
  }

  dds::Participant& participant() { return participant_; }
  fdds::DataReader* acks() { return acks_; }
  const std::string& source() const { return source_; }

 private:
  std::string unit_, source_;
  uint64_t seq_ = 0;
  dds::Participant participant_;
  fdds::DataWriter* commands_ = nullptr;
  fdds::DataReader *acks_ = nullptr, *state_ = nullptr, *status_ = nullptr;
};

}  // namespace granflow::test
