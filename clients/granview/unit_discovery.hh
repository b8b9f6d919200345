// UnitDiscovery: finds the units on a domain (granview --all) from the
// writers Fast DDS discovers: a writer on rt/granflow/<unit>/status is a
// daemon (or a replay) of <unit>. Installed as the participant's listener at
// creation, so no writer is missed; the callback only records the name (the
// bridge thread creates the readers).
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace granflow::granview {

/// The unit in a status topic's name, "rt/granflow/<unit>/status" -> <unit>,
/// if it is one and the unit name is valid.
std::optional<std::string> unit_of_status_topic(const std::string& topic);

class UnitDiscovery : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  /// Every unit seen so far.
  std::set<std::string> units() const;

 private:
  mutable std::mutex mutex_;
  std::set<std::string> units_;
};

}  // namespace granflow::granview
