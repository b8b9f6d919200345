// dds_frame_dump DOMAIN UNIT DIR: a separate process that reads
// rt/granflow/UNIT/fields and writes every FieldFrame it receives, as
// published, to DIR/frame-<step>.json (written under a temporary name and
// renamed, so a reader never sees half a file): {"step", "sim_time", "nx",
// "ny", "nz", "h", "hy", "origin", "phi", "velocity", "stress", "surface"},
// the arrays flat in the frame's order, each float32 printed so that it reads
// back to the same float (null for a non-finite one). Runs until SIGTERM or
// SIGINT (exit 0). For the browser test: it checks what the page draws
// against the frame the daemon published (run in a private namespace).
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "dds/participant.hh"
#include "granflow.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

std::atomic<bool> stop{false};

void on_signal(int) { stop = true; }

void append_array(std::string& out, const char* name, const std::vector<float>& values) {
  out += fmt::format(", \"{}\": [", name);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += std::isfinite(values[i]) ? fmt::format("{:.9g}", values[i]) : std::string("null");
  }
  out += ']';
}

std::string frame_json(const granflow::FieldFrame& f) {
  std::string out = fmt::format(
      "{{\"step\": {}, \"sim_time\": {:.17g}, \"nx\": {}, \"ny\": {}, \"nz\": {}, \"h\": {:.17g}, \"hy\": {:.17g}, "
      "\"origin\": [{:.17g}, {:.17g}, {:.17g}]",
      f.step(), f.sim_time(), f.nx(), f.ny(), f.nz(), f.h(), f.hy(), f.origin()[0], f.origin()[1], f.origin()[2]);
  append_array(out, "phi", f.phi());
  append_array(out, "velocity", f.velocity());
  append_array(out, "stress", f.stress());
  append_array(out, "surface", f.surface());
  append_array(out, "solid", f.solid());
  out += "}\n";
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: dds_frame_dump DOMAIN UNIT DIR\n");
    return 64;
  }
  const int domain = std::stoi(argv[1]);
  const std::string unit = argv[2];
  const std::filesystem::path dir = argv[3];
  std::filesystem::create_directories(dir);
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);

  granflow::dds::route_dds_log_to_stderr();
  granflow::dds::Participant participant(domain, "dds_frame_dump", granflow::dds::TransportConfig{});
  fdds::DataReader* reader = participant.create_reader(unit, granflow::dds::TopicKind::fields);
  granflow::FieldFrame frame;
  fdds::SampleInfo info;
  long written = 0;
  while (!stop) {
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000));
    while (reader->take_next_sample(&frame, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::filesystem::path file = dir / fmt::format("frame-{}.json", frame.step());
      const std::filesystem::path tmp = dir / fmt::format(".frame-{}.json.tmp", frame.step());
      {
        std::ofstream out(tmp);
        out << frame_json(frame);
        if (!out) {
          std::fprintf(stderr, "dds_frame_dump: cannot write %s\n", tmp.c_str());
          return 74;
        }
      }
      std::filesystem::rename(tmp, file);
      ++written;
    }
  }
  std::printf("dds_frame_dump: %ld frames written to %s\n", written, dir.c_str());
  return 0;
}
