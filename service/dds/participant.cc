#include "dds/participant.hh"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "dds/topic_qos.hh"
#include "granflowPubSubTypes.h"
#include "model/errors.hh"

namespace granflow::dds {

void route_dds_log_to_stderr() {
  using eprosima::fastdds::dds::Log;
  Log::ClearConsumers();
  auto consumer = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
  consumer->stderr_threshold(Log::Kind::Error);
  Log::RegisterConsumer(std::move(consumer));
  Log::SetVerbosity(Log::Kind::Error);
}

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

void load_profile_file(const std::string& path, const char* what) {
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw ConfigError(fmt::format("{} '{}': Fast DDS could not load it (missing or not a valid profiles XML)",
                                  what, path));
}

Locator_t udp_locator(const std::string& address) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  locator.port = 0;  // filled in per participant id by Fast DDS
  return locator;
}

/// The participant QoS: the default profile's, with the transports and
/// discovery replaced from `config` (DESIGN.md §4: loopback unless named).
fdds::DomainParticipantQos participant_qos(const std::string& name, const TransportConfig& config) {
  fdds::DomainParticipantQos qos = fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
  // Participant discovery (SPDP) is never encrypted, not even by DDS-Security:
  // a secured participant announces no unit, host or pid.
  qos.name(config.security.enabled() ? "granflow" : name);
  if (config.security.enabled())
    for (const auto& [key, value] : security_properties(config.security))
      qos.properties().properties().emplace_back(key, value);
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  if (config.shared_memory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(config.shm_segment_bytes);
    transport.user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = config.interfaces.empty() ? std::vector<std::string>{"127.0.0.1"} : config.interfaces;
  udp->maxInitialPeersRange = config.participant_slots;
  transport.user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  if (!config.discovery_peers.empty()) {
    // Unicast discovery: announce to every slot of every peer, listen on the
    // first allowed interface; no multicast at all (a private namespace's
    // loopback may not carry it).
    for (const auto& peer : config.discovery_peers) builtin.initialPeersList.push_back(udp_locator(peer));
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator(udp->interfaceWhiteList.front()));
    builtin.avoid_builtin_multicast = true;
    // A running participant tells a newcomer about itself only at its next
    // periodic announcement (Fast DDS 2.9, unicast discovery): at the default
    // 3 s a fresh granctl waited ~3 s for the daemon; at 0.25 s it matches in
    // ~0.3 s, for 4 x participant_slots small datagrams a second on loopback.
    builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 250'000'000);
  }
  return qos;
}

void register_types(fdds::DomainParticipant& participant) {
  const fdds::TypeSupport types[] = {
      fdds::TypeSupport(new granflow::BoundaryCommandPubSubType()),
      fdds::TypeSupport(new granflow::CommandAckPubSubType()),
      fdds::TypeSupport(new granflow::BoundaryStatePubSubType()),
      fdds::TypeSupport(new granflow::FieldFramePubSubType()),
      fdds::TypeSupport(new granflow::ParticleFramePubSubType()),
      fdds::TypeSupport(new granflow::StatusPubSubType()),
      fdds::TypeSupport(new granflow::ReplayCommandPubSubType()),
      fdds::TypeSupport(new granflow::ReplayAckPubSubType()),
  };
  for (const auto& type : types)
    if (type.register_type(&participant) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(fmt::format("DDS: cannot register type {}", type.get_type_name()));
}

}  // namespace

void load_profiles(const std::string& explicit_file) {
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env && *env)
    load_profile_file(env, "FASTRTPS_DEFAULT_PROFILES_FILE");
  if (!explicit_file.empty()) load_profile_file(explicit_file, "DDS profiles file");
}

Participant::Participant(int domain, const std::string& name, const TransportConfig& config,
                         fdds::DomainParticipantListener* discovery)
    : domain_(domain), permissions_(config.security.permissions) {
  validate_domain_id(domain);
  validate(config);
  load_profiles(config.profiles_file);
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain), participant_qos(name, config), discovery, fdds::StatusMask::none());
  if (!participant_ && config.security.enabled())
    throw ConfigError(fmt::format("DDS-Security: Fast DDS refused the secured participant on domain {} (its log "
                                  "says why; the files passed the checks: is domain {} in the governance and the "
                                  "permissions '{}'?)", domain, domain, config.security.permissions));
  if (!participant_) throw std::runtime_error(fmt::format("DDS: cannot create a participant on domain {}", domain));
  try {
    register_types(*participant_);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (!publisher_) throw std::runtime_error("DDS: cannot create the publisher");
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!subscriber_) throw std::runtime_error("DDS: cannot create the subscriber");
  } catch (...) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw;
  }
}

Participant::~Participant() {
  // Readers and writers first, then publisher/subscriber and topics, then the participant.
  if (publisher_) publisher_->delete_contained_entities();
  if (subscriber_) subscriber_->delete_contained_entities();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& unit, TopicKind kind) {
  validate_unit_name(unit);
  const std::string name = topic_name(unit, kind);
  if (const auto found = topics_.find(name); found != topics_.end()) return found->second;
  fdds::Topic* created = participant_->create_topic(name, type_name(kind), fdds::TOPIC_QOS_DEFAULT);
  if (!created) throw std::runtime_error(fmt::format("DDS: cannot create topic {}", name));
  topics_.emplace(name, created);
  return created;
}

fdds::DataWriter* Participant::create_writer(const std::string& unit, TopicKind kind,
                                             fdds::DataWriterListener* listener) {
  fdds::DataWriter* writer = publisher_->create_datawriter(topic(unit, kind), writer_qos(kind), listener);
  if (!writer && !permissions_.empty())
    throw PermissionDenied(fmt::format("DDS-Security: the permissions '{}' do not allow publishing on {} "
                                       "(Fast DDS refused the writer)", permissions_, topic_name(unit, kind)));
  if (!writer) throw std::runtime_error(fmt::format("DDS: cannot create a writer on {}", topic_name(unit, kind)));
  return writer;
}

fdds::DataReader* Participant::create_reader(const std::string& unit, TopicKind kind,
                                             fdds::DataReaderListener* listener) {
  fdds::DataReader* reader = subscriber_->create_datareader(topic(unit, kind), reader_qos(kind), listener);
  if (!reader && !permissions_.empty())
    throw PermissionDenied(fmt::format("DDS-Security: the permissions '{}' do not allow subscribing to {} "
                                       "(Fast DDS refused the reader)", permissions_, topic_name(unit, kind)));
  if (!reader) throw std::runtime_error(fmt::format("DDS: cannot create a reader on {}", topic_name(unit, kind)));
  return reader;
}

void Participant::delete_writer(fdds::DataWriter* writer) {
  if (writer) publisher_->delete_datawriter(writer);
}

void Participant::delete_reader(fdds::DataReader* reader) {
  if (reader) subscriber_->delete_datareader(reader);
}

}  // namespace granflow::dds
