// bench_dds_frames: granflowd's DDS figures on demand (issue 5, benchmarks).
//
//   frames   FieldFrames of the seed silo grid (config/silo_seed.toml, real
//            fields of its continuum; --scene for another grid) from a child
//            process to this one: latency p50/p99 at the daemon's 10 Hz
//            (source timestamp to take, same host clock) and frames per
//            second flat out (each acknowledged before the next is written);
//            unsecured, then secured with DDS-Security (a PKI that
//            deploy/pki/make-pki.sh makes in a temp dir: publisher as
//            granflowd, subscriber as viewer), side by side.
//   daemon   granflowd on a scene for some wall seconds: real-time factor and
//            tau per second from its Status, its CPU use (and at rest: the
//            CPU of the idle daemon).
//
// Both open DDS participants: run inside a private network namespace, e.g.
//   deploy/netns-launch build/tests/bench_dds_frames frames
//   deploy/netns-launch build/tests/bench_dds_frames daemon --scene config/silo_seed.toml --pace max --seconds 60
//   deploy/netns-launch build/tests/bench_dds_frames daemon --scene config/silo_seed.toml
//       --set orifice.open=false --seconds 30 --idle      (one line)
//   deploy/netns-launch build/tests/bench_dds_frames status --unit silo --seconds 10   (a daemon started elsewhere)
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "run/run_model.hh"
#include "dds/field_frame_builder.hh"
#include "dds/participant.hh"
#include "granflow.h"
#include "io/scene_file.hh"
#include "support/child_process.hh"
#include "support/dds_domains.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

const int kDomain = granflow::test::dds_domain::bench_frames;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The transports (and security) of `dds_config`; the defaults (shared memory + UDP) for "".
granflow::dds::TransportConfig transport(const std::string& dds_config) {
  return dds_config.empty() ? granflow::dds::TransportConfig{} : granflow::dds::read_transport_config(dds_config);
}

/// The child: publishes the seed silo's FieldFrame `count` times at `hz` (0 = flat out).
int publish(const std::string& scene_path, std::vector<std::string> sets, int count, double hz,
            const std::string& dds_config) {
  sets.push_back("discrete.enabled=false");  // the grid and its fields; no packing needed
  granflow::Scene scene = granflow::load_scene(scene_path, sets);
  granflow::RunModel model(scene);
  std::vector<double> velocity;
  granflow::FieldFrame frame;
  granflow::dds::fill_field_frame(frame, "bench", model.continuum().grid(), model.frame(velocity));

  granflow::dds::Participant participant(kDomain, "bench_publisher", transport(dds_config));
  fdds::DataWriter* writer = participant.create_writer("bench", granflow::dds::TopicKind::fields);
  fdds::PublicationMatchedStatus matched{};
  for (int i = 0; i < 3000 && matched.current_count == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    writer->get_publication_matched_status(matched);
  }
  if (matched.current_count == 0) return 69;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto start = Clock::now();
  for (int f = 0; f < count; ++f) {
    if (hz > 0) std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                          std::chrono::duration<double>(f / hz)));
    frame.step(static_cast<uint64_t>(f));
    if (!writer->write(&frame)) return 70;
    // Flat out: the next frame once the reader has acknowledged this one (keep-last 1 would
    // otherwise replace unsent frames, and the rate would say nothing).
    if (hz == 0 && writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) != ReturnCode_t::RETCODE_OK)
      return 70;
  }
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  return 0;
}

/// CPU seconds (user + system) this process has used.
double own_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Received {
  std::vector<double> latency_ms;
  double cpu_seconds = 0;  ///< both processes, from the first frame to the last (the cost of frames 2..N)
  long frames = 0;
  double seconds = 0;
  size_t bytes = 0;
};

/// The --dds-config files of one run: none (unsecured), or a PKI's roles.
struct Security {
  std::string publisher, subscriber;
};

Received receive(const std::string& self, const std::string& scene, const std::vector<std::string>& sets, int count,
                 double hz, const Security& security) {
  granflow::dds::Participant participant(kDomain, "bench_subscriber", transport(security.subscriber));
  fdds::DataReader* reader = participant.create_reader("bench", granflow::dds::TopicKind::fields);
  std::vector<std::string> argv{self, "publish", "--scene", scene, "--count", std::to_string(count), "--hz",
                                std::to_string(hz), "--dds-config", security.publisher};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  granflow::test::ChildProcess child(argv);
  Received r;
  granflow::FieldFrame frame;
  fdds::SampleInfo info;
  Clock::time_point first{};
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (Clock::now() < deadline) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 200'000'000))) {
      if (!child.running()) break;
      continue;
    }
    while (reader->take_next_sample(&frame, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      eprosima::fastrtps::Time_t now;
      eprosima::fastrtps::Time_t::now(now);
      const double sent = info.source_timestamp.seconds() + info.source_timestamp.nanosec() * 1e-9;
      const double got = now.seconds + now.nanosec * 1e-9;
      r.latency_ms.push_back(1e3 * (got - sent));
      if (r.frames++ == 0) {
        first = Clock::now();
        r.cpu_seconds = -(child.cpu_seconds() + own_cpu_seconds());
      }
      r.seconds = std::chrono::duration<double>(Clock::now() - first).count();
      r.bytes = 4 * (frame.phi().size() + frame.velocity().size() + frame.stress().size() + frame.surface().size() +
                      frame.solid().size());
      if (frame.step() + 1 == static_cast<uint64_t>(count)) goto done;
    }
  }
done:
  r.cpu_seconds += child.cpu_seconds() + own_cpu_seconds();
  const auto code = child.wait_for(20);
  if (!code || *code != 0) std::fprintf(stderr, "publisher failed (%d): %s\n", code ? *code : -1, child.err().c_str());
  return r;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

int frames(const std::string& self, const std::string& scene, const std::vector<std::string>& sets) {
  granflow::test::TempDir tmp;
  const auto pki = granflow::test::run_process({GRANFLOW_SOURCE_DIR "/deploy/pki/make-pki.sh", tmp.file("pki")});
  if (pki.exit_code != 0) {
    std::fprintf(stderr, "make-pki.sh failed: %s\n", pki.err.c_str());
    return 1;
  }
  const std::vector<std::pair<const char*, Security>> runs{
      {"unsecured", {}}, {"secured", {tmp.file("pki/granflowd.toml"), tmp.file("pki/viewer.toml")}}};
  bool ok = true;
  for (const auto& [name, security] : runs) {
    const Received paced = receive(self, scene, sets, 100, 10.0, security);
    std::printf("%-9s frames at 10 Hz: %ld of 100 received, %.3g MB each; latency p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
                name, paced.frames, paced.bytes / 1e6, percentile(paced.latency_ms, 0.5),
                percentile(paced.latency_ms, 0.99), percentile(paced.latency_ms, 1.0));
    const Received flat = receive(self, scene, sets, 500, 0.0, security);
    std::printf("%-9s frames flat out (each acknowledged before the next): %ld of 500 received, %.1f frames/s (%.0f MB/s); "
                "latency p50 %.3f ms, p99 %.3f ms; CPU %.3f ms per frame (both processes)\n",
                name, flat.frames, flat.seconds > 0 ? (flat.frames - 1) / flat.seconds : 0.0,
                flat.seconds > 0 ? (flat.frames - 1) * flat.bytes / flat.seconds / 1e6 : 0.0,
                percentile(flat.latency_ms, 0.5), percentile(flat.latency_ms, 0.99),
                flat.frames > 1 ? 1e3 * flat.cpu_seconds / (flat.frames - 1) : 0.0);
    std::fflush(stdout);
    ok = ok && paced.frames > 0 && flat.frames > 0;
  }
  return ok ? 0 : 1;
}

int daemon(const std::string& granflowd, const std::string& scene, const std::vector<std::string>& sets,
           const std::string& pace, double seconds, bool idle) {
  std::vector<std::string> argv{granflowd, "--scene", scene, "--unit", "bench", "--domain", std::to_string(kDomain),
                                "--pace", pace, "--status-hz", "1"};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  granflow::test::ChildProcess child(argv);
  granflow::dds::Participant participant(kDomain, "bench_status", granflow::dds::TransportConfig{});
  fdds::DataReader* reader = participant.create_reader("bench", granflow::dds::TopicKind::status);
  granflow::Status status, first;
  fdds::SampleInfo info;
  bool started = false;
  double cpu0 = 0;
  Clock::time_point t0{};
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds + 600);
  while (Clock::now() < deadline && child.running()) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(1, 0))) continue;
    while (reader->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::printf("  t = %8.3f tau  wall %7.2f s  rtf %.4f  %.4g tau/s  steps %llu  particles %llu  out %llu  %s %s\n",
                  status.sim_time(), status.wall_time(), status.real_time_factor(), status.tau_per_wall_second(),
                  static_cast<unsigned long long>(status.continuum_steps()),
                  static_cast<unsigned long long>(status.particles()),
                  static_cast<unsigned long long>(status.discharged()), status.health().c_str(),
                  status.health_message().c_str());
      const bool ready = idle ? status.health() == "idle" : status.continuum_steps() > 0;
      if (!started && ready) {
        started = true, first = status, cpu0 = child.cpu_seconds(), t0 = Clock::now();
      } else if (started && seconds_since(t0) >= seconds) {
        const double cpu_seconds = child.cpu_seconds() - cpu0;
        const double cpu = cpu_seconds / seconds_since(t0);
        const double wall = status.wall_time() - first.wall_time();
        const double tau = status.sim_time() - first.sim_time();
        // tau per CPU second: what the model costs, whatever share of the (shared) machine it got.
        std::printf("granflowd %s --pace %s over %.1f s: %.4g tau/s, real-time factor %.4f (1 mm beads), CPU %.4f "
                    "cores (%.4g tau per CPU second), %s\n",
                    scene.c_str(), pace.c_str(), wall, tau / wall, tau / wall * std::sqrt(1e-3 / 9.81), cpu,
                    cpu_seconds > 0 ? tau / cpu_seconds : 0.0, status.health().c_str());
        child.signal(SIGTERM);
        child.wait_for(10);
        return 0;
      }
    }
  }
  std::fprintf(stderr, "granflowd stopped or never got there:\n%s\n", child.err().c_str());
  return 1;
}

/// Prints the Status of `unit` on `domain` for `seconds` (a daemon started elsewhere).
int status(const std::string& unit, int domain, double seconds) {
  granflow::dds::Participant participant(domain, "bench_status", granflow::dds::TransportConfig{});
  fdds::DataReader* reader = participant.create_reader(unit, granflow::dds::TopicKind::status);
  granflow::Status s;
  fdds::SampleInfo info;
  long samples = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < seconds) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 200'000'000))) continue;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++samples;
      std::printf("  t = %8.3f tau  wall %7.2f s  rtf %.4f  %.4g tau/s  steps %llu  %s %s\n", s.sim_time(),
                  s.wall_time(), s.real_time_factor(), s.tau_per_wall_second(),
                  static_cast<unsigned long long>(s.continuum_steps()), s.health().c_str(), s.health_message().c_str());
    }
  }
  std::printf("%ld Status samples of unit '%s' in %.1f s\n", samples, unit.c_str(), seconds);
  return samples > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_dds_frames: granflowd's DDS figures (FieldFrame latency and rate; the daemon's pace and CPU)"};
  app.require_subcommand(1);
  std::string scene = std::string(GRANFLOW_SOURCE_DIR) + "/config/silo_seed.toml";
  int count = 100;
  double hz = 10;
  std::vector<std::string> sets;
  CLI::App* pub = app.add_subcommand("publish", "(internal) the publishing child");
  pub->add_option("--scene", scene);
  pub->add_option("--count", count);
  pub->add_option("--hz", hz);
  pub->add_option("--set", sets);
  std::string dds_config;
  pub->add_option("--dds-config", dds_config);
  CLI::App* fr = app.add_subcommand("frames", "FieldFrames of the seed silo grid between two processes, unsecured and with DDS-Security");
  fr->add_option("--scene", scene, "Scene whose grid the frames have")->capture_default_str();
  fr->add_option("--set", sets, "Scene overrides (e.g. grid.y_layers=8 for a deeper grid)");
  std::string pace = "realtime";
  double seconds = 30;
  bool idle = false;
  CLI::App* dm = app.add_subcommand("daemon", "granflowd's real-time factor and CPU on a scene");
  dm->add_option("--scene", scene)->capture_default_str();
  dm->add_option("--set", sets, "Scene overrides for granflowd");
  dm->add_option("--pace", pace)->capture_default_str();
  dm->add_option("--seconds", seconds, "Wall seconds to measure")->capture_default_str();
  dm->add_flag("--idle", idle, "Measure from the moment the daemon reports idle");
  std::string unit = "silo";
  int domain = 0;
  CLI::App* st = app.add_subcommand("status", "Print the Status of a running granflowd");
  st->add_option("--unit", unit)->capture_default_str();
  st->add_option("--domain", domain)->capture_default_str();
  st->add_option("--seconds", seconds, "How long to listen")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (st->parsed()) return status(unit, domain, seconds);
  if (pub->parsed()) return publish(scene, sets, count, hz, dds_config);
  if (fr->parsed()) return frames(argv[0], scene, sets);
  return daemon(GRANFLOWD_BIN, scene, sets, pace, seconds, idle);
}
