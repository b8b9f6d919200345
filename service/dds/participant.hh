// Participant: one Fast DDS DomainParticipant with granflow's types
// registered, one publisher and one subscriber, and the topics of any number
// of units. Transports are built in code from a TransportConfig, after any
// XML profile is loaded, so no profile can turn the built-in (all-interface,
// multicast) transports back on. Entities are created in order, each checked,
// and deleted in reverse order by the destructor.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <stdexcept>
#include <string>

#include "dds/topic_names.hh"
#include "dds/transport_config.hh"

namespace granflow::dds {

/// A DDS-Security permissions document does not let this participant publish
/// or subscribe on a topic (Fast DDS refused the writer or reader). granctl
/// exits 77 (EX_NOPERM) on it.
struct PermissionDenied : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Loads the XML profiles Fast DDS would load on its own (the file named by
/// FASTRTPS_DEFAULT_PROFILES_FILE) and `explicit_file` if not empty, checking
/// each: a file that fails to load is a ConfigError, never a silent fallback.
void load_profiles(const std::string& explicit_file);

/// Routes Fast DDS's own log to stderr, errors only (in a private network
/// namespace it warns about missing MAC addresses every time), so a client's
/// stdout carries only its results (--json stays parseable).
void route_dds_log_to_stderr();

class Participant {
 public:
  /// Joins `domain` (0..232) as `name` (shown to DDS tools). Throws
  /// ConfigError for a bad domain, config or profile; std::runtime_error if
  /// Fast DDS refuses an entity. `discovery`, if given, is installed at
  /// creation (so it sees every remote endpoint) with no status mask: it
  /// gets discovery callbacks only (e.g. granview --all finding units).
  /// With config.security set, every file is checked first and a participant
  /// Fast DDS refuses is a ConfigError too (never an insecure fallback); a
  /// secured participant is named "granflow" whatever `name` says.
  Participant(int domain, const std::string& name, const TransportConfig& config,
              eprosima::fastdds::dds::DomainParticipantListener* discovery = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `unit`'s topic `kind` with the topic's QoS (topic_qos.hh).
  /// Owned by the participant (deleted with it, or by delete_writer).
  /// Throws PermissionDenied when secured and Fast DDS refuses it.
  eprosima::fastdds::dds::DataWriter* create_writer(
      const std::string& unit, TopicKind kind, eprosima::fastdds::dds::DataWriterListener* listener = nullptr);
  /// A reader on `unit`'s topic `kind` with the topic's QoS (PermissionDenied as for writers).
  eprosima::fastdds::dds::DataReader* create_reader(
      const std::string& unit, TopicKind kind, eprosima::fastdds::dds::DataReaderListener* listener = nullptr);
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);
  void delete_reader(eprosima::fastdds::dds::DataReader* reader);

  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }
  int domain() const { return domain_; }

 private:
  /// The topic `kind` of `unit`, created on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& unit, TopicKind kind);

  int domain_;
  std::string permissions_;  ///< the permissions document when secured, else empty
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;  ///< by topic name
};

}  // namespace granflow::dds
