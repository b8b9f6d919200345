#include "granview/unit_discovery.hh"

#include "dds/topic_names.hh"

namespace granflow::granview {

std::optional<std::string> unit_of_status_topic(const std::string& topic) {
  static const std::string prefix = "rt/granflow/", suffix = "/status";
  if (topic.size() <= prefix.size() + suffix.size() || topic.compare(0, prefix.size(), prefix) != 0 ||
      topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  std::string unit = topic.substr(prefix.size(), topic.size() - prefix.size() - suffix.size());
  try {
    dds::validate_unit_name(unit);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (dds::topic_name(unit, dds::TopicKind::status) != topic) return std::nullopt;
  return unit;
}

void UnitDiscovery::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                           eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
  if (const auto unit = unit_of_status_topic(info.info.topicName().to_string())) {
    std::lock_guard lock(mutex_);
    units_.insert(*unit);
  }
}

std::set<std::string> UnitDiscovery::units() const {
  std::lock_guard lock(mutex_);
  return units_;
}

}  // namespace granflow::granview
