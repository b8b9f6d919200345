#include "granview/command_channel.hh"

#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "granctl/command_client.hh"

namespace granflow::granview {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

const char* outcome_name(CommandResult::Outcome outcome) {
  switch (outcome) {
    case CommandResult::Outcome::accepted: return "accepted";
    case CommandResult::Outcome::rejected: return "rejected";
    case CommandResult::Outcome::no_daemon: return "no_daemon";
    case CommandResult::Outcome::no_answer: return "no_answer";
  }
  return "";
}

std::string granview_source() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "unknown");
  return fmt::format("granview@{}:{}", host, static_cast<long>(getpid()));
}

CommandChannel::CommandChannel(dds::Participant& participant, std::string unit)
    : participant_(participant), unit_(std::move(unit)), source_(granview_source()) {
  acks_ = participant_.create_reader(unit_, dds::TopicKind::ack);
  try {
    commands_ = participant_.create_writer(unit_, dds::TopicKind::command);
  } catch (...) {  // e.g. dds::PermissionDenied: no half-made channel left behind
    participant_.delete_reader(acks_);
    throw;
  }
}

CommandChannel::~CommandChannel() {
  participant_.delete_writer(commands_);
  participant_.delete_reader(acks_);
}

std::uint64_t CommandChannel::next_seq() {
  // Microseconds since the epoch (granctl's fresh_seq: unique across restarts
  // that reuse a pid), and always above the last one sent.
  last_seq_ = std::max(last_seq_ + 1, granctl::fresh_seq());
  return last_seq_;
}

CommandResult CommandChannel::send(granflow::BoundaryCommand command, double timeout_seconds) {
  std::lock_guard lock(one_at_a_time_);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_seconds));
  command.unit(unit_);
  command.source(source_);
  command.seq(next_seq());
  CommandResult result;
  result.command = command;

  fdds::PublicationMatchedStatus publication{};
  fdds::SubscriptionMatchedStatus subscription{};
  for (;;) {
    commands_->get_publication_matched_status(publication);
    acks_->get_subscription_matched_status(subscription);
    if (publication.current_count > 0 && subscription.current_count > 0) break;
    if (Clock::now() >= end) {
      result.outcome = CommandResult::Outcome::no_daemon;
      result.detail = fmt::format("no daemon of unit '{}' on domain {} within {} s ({})", unit_, participant_.domain(),
                                  timeout_seconds,
                                  publication.current_count == 0 ? "nobody reads its commands"
                                                                 : "nobody writes its acks");
      return result;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  // Acks of earlier commands that came after their timeout: not ours.
  granflow::CommandAck ack;
  fdds::SampleInfo info;
  while (acks_->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
  }

  const auto sent = Clock::now();
  if (!commands_->write(&command)) {
    result.outcome = CommandResult::Outcome::no_answer;
    result.detail = "DDS refused to write the command";
    return result;
  }
  for (;;) {
    while (acks_->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || ack.source() != command.source() || ack.seq() != command.seq()) continue;
      result.ack = ack;
      result.round_trip_seconds = std::chrono::duration<double>(Clock::now() - sent).count();
      result.outcome = ack.accepted() ? CommandResult::Outcome::accepted : CommandResult::Outcome::rejected;
      return result;
    }
    const double left = std::chrono::duration<double>(end - Clock::now()).count();
    if (left <= 0) break;
    acks_->wait_for_unread_message(eprosima::fastrtps::Duration_t(static_cast<long double>(std::min(left, 0.2))));
  }
  result.outcome = CommandResult::Outcome::no_answer;
  result.detail = fmt::format("the daemon of unit '{}' did not acknowledge seq {} within {} s", unit_, command.seq(),
                              timeout_seconds);
  return result;
}

}  // namespace granflow::granview
