// dds_frame_source DOMAIN UNIT FRAMES CELLS: a separate process that waits
// for a reader on rt/granflow/UNIT/fields, publishes FRAMES FieldFrames of
// CELLS cells each (values a reader can check: phi[i] = frame + i * 1e-6),
// waits until they are acknowledged and exits 0; 69 if no reader matched
// within 20 s. For the DDS transport tests (run in a private namespace).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "dds/participant.hh"
#include "granflow.h"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: dds_frame_source DOMAIN UNIT FRAMES CELLS\n");
    return 64;
  }
  const int domain = std::stoi(argv[1]);
  const std::string unit = argv[2];
  const int frames = std::stoi(argv[3]);
  const std::size_t cells = std::stoul(argv[4]);

  granflow::dds::Participant participant(domain, "dds_frame_source", granflow::dds::TransportConfig{});
  fdds::DataWriter* writer = participant.create_writer(unit, granflow::dds::TopicKind::fields);

  fdds::PublicationMatchedStatus matched{};
  for (int i = 0; i < 2000 && matched.current_count == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    writer->get_publication_matched_status(matched);
  }
  if (matched.current_count == 0) {
    std::fprintf(stderr, "dds_frame_source: no reader matched\n");
    return 69;
  }

  granflow::FieldFrame frame;
  frame.unit(unit);
  frame.nx(static_cast<uint32_t>(cells));
  frame.ny(1);
  frame.nz(1);
  frame.h(2.5);
  frame.hy(8.0);
  for (int f = 0; f < frames; ++f) {
    frame.step(static_cast<uint64_t>(f));
    frame.sim_time(0.1 * f);
    frame.phi().resize(cells);
    frame.velocity().resize(3 * cells);
    frame.stress().resize(6 * cells);
    frame.surface().resize(cells);
    for (std::size_t i = 0; i < cells; ++i) frame.phi()[i] = static_cast<float>(f + i * 1e-6);
    for (std::size_t i = 0; i < 3 * cells; ++i) frame.velocity()[i] = static_cast<float>(-f);
    for (std::size_t i = 0; i < 6 * cells; ++i) frame.stress()[i] = static_cast<float>(i % 6);
    if (!writer->write(&frame)) {
      std::fprintf(stderr, "dds_frame_source: write failed at frame %d\n", f);
      return 70;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "dds_frame_source: frames not acknowledged\n");
    return 70;
  }
  return 0;
}
