#include "dds/topic_qos.hh"

namespace granflow::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

/// The policies writer and reader share for a topic.
struct TopicPolicies {
  fdds::ReliabilityQosPolicyKind reliability = fdds::RELIABLE_RELIABILITY_QOS;
  fdds::DurabilityQosPolicyKind durability = fdds::VOLATILE_DURABILITY_QOS;
  fdds::HistoryQosPolicyKind history = fdds::KEEP_LAST_HISTORY_QOS;
  int depth = 1;
  bool asynchronous = false;  ///< writer: hand samples to Fast DDS's sender thread
  /// Payload memory: preallocated and grown to the largest sample seen (the
  /// frames: same size every time), or allocated per sample and freed once
  /// it is taken (commands and acks: small, but anyone may send a 10 kB
  /// string, and a pool grown to that would keep it forever, per slot).
  eprosima::fastrtps::rtps::MemoryManagementPolicy_t memory =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
};

TopicPolicies policies(TopicKind kind) {
  TopicPolicies p;
  switch (kind) {
    case TopicKind::command:
    case TopicKind::ack:
    case TopicKind::replay_command:
    case TopicKind::replay_ack:
      p.history = fdds::KEEP_ALL_HISTORY_QOS;
      p.depth = 100;
      p.memory = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
      break;
    case TopicKind::state:
    case TopicKind::status:
      p.durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
    case TopicKind::fields:
      p.asynchronous = true;
      break;
    case TopicKind::particles:
      p.reliability = fdds::BEST_EFFORT_RELIABILITY_QOS;
      p.asynchronous = true;
      break;
  }
  return p;
}

}  // namespace

fdds::DataWriterQos writer_qos(TopicKind kind) {
  const TopicPolicies p = policies(kind);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = p.reliability;
  qos.durability().kind = p.durability;
  qos.history().kind = p.history;
  qos.history().depth = p.depth;
  qos.endpoint().history_memory_policy = p.memory;
  if (p.asynchronous) qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

fdds::DataReaderQos reader_qos(TopicKind kind) {
  const TopicPolicies p = policies(kind);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = p.reliability;
  qos.durability().kind = p.durability;
  qos.history().kind = p.history;
  qos.history().depth = p.depth;
  qos.endpoint().history_memory_policy = p.memory;
  return qos;
}

}  // namespace granflow::dds
