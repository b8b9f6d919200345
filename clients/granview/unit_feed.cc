#include "granview/unit_feed.hh"

#include <spdlog/spdlog.h>

#include <chrono>

#include "granctl/report.hh"
#include "granview/frame_json.hh"

namespace granflow::granview {

namespace fdds = eprosima::fastdds::dds;

namespace {

/// Takes every unread sample of `reader`, keeping the newest valid one.
template <class Sample>
std::optional<Sample> take_newest(fdds::DataReader& reader) {
  std::optional<Sample> newest;
  Sample sample;
  fdds::SampleInfo info;
  while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) newest = sample;
  return newest;
}

std::string without_newline(std::string s) {
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string sse_event(const std::string& name, const std::string& json) {
  return "event: " + name + "\ndata: " + json + "\n\n";
}

UnitFeed::UnitFeed(dds::Participant& participant, std::string unit, bool with_commands)
    : participant_(participant),
      name_(std::move(unit)),
      commands_(with_commands ? std::make_unique<CommandChannel>(participant, name_) : nullptr) {
  fields_ = participant_.create_reader(name_, dds::TopicKind::fields);
  status_ = participant_.create_reader(name_, dds::TopicKind::status);
  state_ = participant_.create_reader(name_, dds::TopicKind::state);
}

UnitFeed::~UnitFeed() {
  participant_.delete_reader(state_);
  participant_.delete_reader(status_);
  participant_.delete_reader(fields_);
}

bool UnitFeed::poll(EventBoard& board, bool frame_due) {
  if (const auto status = take_newest<granflow::Status>(*status_)) {
    history_.add({unix_seconds(), status->sim_time(), status->discharge_rate(), status->real_time_factor()});
    std::string json = without_newline(granctl::status_json(*status));
    board.publish(name_ + "/status", sse_event("status", json));
    std::lock_guard lock(json_mutex_);
    status_json_ = std::move(json);
  }
  if (const auto state = take_newest<granflow::BoundaryState>(*state_)) {
    std::string json = without_newline(granctl::state_json(*state));
    board.publish(name_ + "/state", sse_event("state", json));
    std::lock_guard lock(json_mutex_);
    state_json_ = std::move(json);
  }
  if (!frame_due) return false;
  const auto frame = take_newest<granflow::FieldFrame>(*fields_);
  if (!frame) return false;
  try {
    board.publish(name_ + "/frame", sse_event("frame", frame_json(*frame)));
  } catch (const std::exception& e) {  // a malformed frame is skipped, never fatal
    spdlog::warn("unit {}: frame at step {} skipped: {}", name_, frame->step(), e.what());
    return false;
  }
  return true;
}

std::string UnitFeed::state_json() const {
  std::lock_guard lock(json_mutex_);
  return state_json_;
}

std::string UnitFeed::status_json() const {
  std::lock_guard lock(json_mutex_);
  return status_json_;
}

}  // namespace granflow::granview
