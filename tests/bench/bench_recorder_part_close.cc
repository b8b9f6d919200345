// bench_recorder_part_close: how long granflowd's recorder (SessionRecorder)
// takes to close a part of N field frames, the close of the session file and
// the part's XDMF sidecar together: the handoff stall, since frames handed over
// meanwhile wait (and past two are dropped). Also the writer thread's CPU time
// per frame while the part is written (the process's CPU time less the main
// thread's: robust against a loaded machine, where wall times per frame mostly
// measure the scheduler). Each part is a fresh recording of the scene's model,
// one continuum step per frame, each frame handed over once the one before is
// written (none dropped). Example:
//
//   build/tests/bench_recorder_part_close config/silo_w40.toml --frames 200,2000 --set discrete.enabled=false
#include <time.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "daemon/session_recorder.hh"
#include "io/scene_file.hh"
#include "run/logging.hh"
#include "run/run_model.hh"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// CPU seconds of `clock` (CLOCK_PROCESS_CPUTIME_ID, CLOCK_THREAD_CPUTIME_ID).
double cpu_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// One part's figures.
struct PartFigures {
  double writer_cpu = 0;  ///< CPU seconds of the other threads (the writer's) while its frames were fed
  double close = 0;       ///< wall seconds of the close: file closed, sidecar in place, writer thread joined
};

PartFigures record_one_part(const granflow::Scene& scene, const std::string& path, long frames) {
  using namespace granflow;
  std::unique_ptr<RunModel> model = make_run_model(scene);
  const RecorderOptions options{.path = path, .hz = 10};
  auto recorder = std::make_unique<SessionRecorder>(options, model->continuum().grid(), scene_to_toml(scene),
                                                    std::nullopt, RecordingInfo{});
  PartFigures figures;
  // Frames are due every 0.1 s of the recorder's clock: hand them a clock that
  // moves 0.1 s per frame, so the part is as long as N frames at 10 Hz.
  Clock::time_point now = Clock::now();
  const double process_before = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
  const double main_before = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  for (long k = 1; k <= frames; ++k) {
    model->step();
    now += std::chrono::milliseconds(100);
    recorder->tick(*model, true, now);
    while (recorder->frames_written() < uint64_t(k)) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  figures.writer_cpu = (cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - process_before) -
                       (cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - main_before);
  const auto start = Clock::now();
  recorder.reset();
  figures.close = seconds_since(start);
  return figures;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace granflow;
  CLI::App app{"Time granflowd's recorder closing a part of N frames (session file and XDMF sidecar)"};
  std::string scene_path, dir = std::filesystem::temp_directory_path() / "bench_recorder_part_close";
  std::vector<long> frame_counts{200, 2000};
  std::vector<std::string> sets;
  int repeats = 3;
  app.add_option("scene", scene_path, "scene file (TOML)")->required();
  app.add_option("--frames", frame_counts, "frames per part (comma separated)")->delimiter(',')->capture_default_str();
  app.add_option("--set", sets, "KEY=VALUE scene override (repeatable)");
  app.add_option("--repeats", repeats, "parts recorded per frame count")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--dir", dir, "directory for the parts (emptied first, removed at the end)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    setup_logging("warn");
    const Scene scene = load_scene(scene_path, sets);
    std::printf("%8s %6s %12s %20s\n", "frames", "run", "close_s", "writer_cpu_ms/frame");
    for (long frames : frame_counts) {
      for (int r = 0; r < repeats; ++r) {
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        const PartFigures f = record_one_part(scene, (std::filesystem::path(dir) / "run.h5").string(), frames);
        std::printf("%8ld %6d %12.4f %20.3f\n", frames, r, f.close, 1e3 * f.writer_cpu / double(frames));
        std::fflush(stdout);
      }
    }
    std::filesystem::remove_all(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_recorder_part_close: %s\n", e.what());
    return 78;
  }
  return 0;
}
