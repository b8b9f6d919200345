#include "granctl/command_client.hh"

#include <fmt/format.h>

#include <chrono>
#include <thread>

namespace granflow::granctl {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Waits until `writer` has a matched reader and `reader` a matched writer.
bool wait_for_daemon(fdds::DataWriter& writer, fdds::DataReader& reader, const Deadline& deadline,
                     std::string& missing) {
  fdds::PublicationMatchedStatus publication{};
  fdds::SubscriptionMatchedStatus subscription{};
  for (;;) {
    writer.get_publication_matched_status(publication);
    reader.get_subscription_matched_status(subscription);
    if (publication.current_count > 0 && subscription.current_count > 0) return true;
    if (deadline.expired()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (publication.current_count == 0 && subscription.current_count == 0)
    missing = fmt::format("no reader on {} and no writer on {}", writer.get_topic()->get_name(),
                          reader.get_topicdescription()->get_name());
  else if (publication.current_count == 0)
    missing = fmt::format("no reader on {}", writer.get_topic()->get_name());
  else
    missing = fmt::format("no writer on {}", reader.get_topicdescription()->get_name());
  return false;
}

}  // namespace

std::uint64_t fresh_seq() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

namespace {

/// The topics and the responder's name of a command type.
struct Protocol {
  dds::TopicKind command, ack;
  const char* responder;  ///< "daemon" or "granreplay", in messages
};

template <class Command, class Ack>
Outcome<Command, Ack> send(dds::Participant& participant, const Command& command, const Deadline& deadline,
                           const Protocol& protocol) {
  Outcome<Command, Ack> outcome;
  outcome.command = command;
  const auto start = Clock::now();
  // Acks first: the reader exists (and is announced) before the command can be sent.
  fdds::DataReader* acks = participant.create_reader(command.unit(), protocol.ack);
  fdds::DataWriter* commands = participant.create_writer(command.unit(), protocol.command);

  if (!wait_for_daemon(*commands, *acks, deadline, outcome.detail)) {
    outcome.result = CommandResult::no_daemon;
    outcome.detail = fmt::format("no {} of unit '{}' on domain {} within the timeout ({})", protocol.responder,
                                 command.unit(), participant.domain(), outcome.detail);
    return outcome;
  }
  outcome.match_seconds = seconds_since(start);

  Command to_send = command;
  const auto sent = Clock::now();
  if (!commands->write(&to_send)) throw std::runtime_error("DDS: writing the command failed");

  Ack ack;
  fdds::SampleInfo info;
  for (;;) {
    while (acks->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || ack.source() != command.source() || ack.seq() != command.seq()) continue;
      outcome.round_trip_seconds = seconds_since(sent);
      outcome.ack = ack;
      outcome.result = ack.accepted() ? CommandResult::accepted : CommandResult::rejected;
      return outcome;
    }
    if (deadline.expired()) break;
    acks->wait_for_unread_message(eprosima::fastrtps::Duration_t(static_cast<long double>(std::min(deadline.remaining(), 0.5))));
  }
  outcome.result = CommandResult::no_answer;
  outcome.detail = fmt::format("the {} of unit '{}' did not acknowledge seq {} within the timeout", protocol.responder,
                               command.unit(), command.seq());
  return outcome;
}

}  // namespace

CommandOutcome send_command(dds::Participant& participant, const granflow::BoundaryCommand& command,
                            const Deadline& deadline) {
  return send<granflow::BoundaryCommand, granflow::CommandAck>(
      participant, command, deadline, {dds::TopicKind::command, dds::TopicKind::ack, "daemon"});
}

ReplayOutcome send_command(dds::Participant& participant, const granflow::ReplayCommand& command,
                           const Deadline& deadline) {
  return send<granflow::ReplayCommand, granflow::ReplayAck>(
      participant, command, deadline, {dds::TopicKind::replay_command, dds::TopicKind::replay_ack, "granreplay"});
}

}  // namespace granflow::granctl
