// The QoS of each topic (DESIGN.md §4 table). Readers and writers of a topic
// use matching settings; every endpoint preallocates with reallocation, since
// the frame types have unbounded sequences (a seed-silo frame is 74 kB; 1.5 MB with 20 y layers).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/topic_names.hh"

namespace granflow::dds {

/// Writer QoS: cmd (boundary and replay) reliable volatile keep-all; ack
/// (boundary and replay) reliable volatile keep-all;
/// state reliable transient-local keep-last 1; fields reliable volatile
/// keep-last 1, asynchronous (never blocks the step loop); particles best
/// effort keep-last 1, asynchronous; status reliable transient-local keep-last 1.
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicKind kind);

/// Reader QoS matching writer_qos(kind).
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicKind kind);

}  // namespace granflow::dds
