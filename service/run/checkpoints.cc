#include "run/checkpoints.hh"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "run/logging.hh"
#include "io/checkpoint_file.hh"
#include "io/scene_file.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// "section.key" of each line where two scene_to_toml() texts differ, with both values.
std::vector<std::string> changed_keys(const std::string& before, const std::string& after) {
  std::istringstream a(before), b(after);
  std::vector<std::string> out;
  std::string section, la, lb;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (la.size() > 2 && la.front() == '[') section = la.substr(1, la.find(']') - 1);
    if (la == lb) continue;
    auto value = [](const std::string& line) {
      const size_t eq = line.find(" = "), hash = line.find(" #");
      std::string v = line.substr(eq + 3, hash == std::string::npos ? std::string::npos : hash - eq - 3);
      while (!v.empty() && v.back() == ' ') v.pop_back();
      return v;
    };
    const std::string key = la.substr(0, la.find(" = "));
    out.push_back(fmt::format("{}.{} (checkpoint {}, --set {})", section, key, value(la), value(lb)));
  }
  return out;
}

}  // namespace

Checkpointer::Checkpointer(double every, std::string dir, std::string scene_toml, double start_time)
    : every_(every), dir_(dir.empty() ? std::string(".") : std::move(dir)), scene_toml_(std::move(scene_toml)) {
  if (!(every_ > 0) || !std::isfinite(every_)) throw UsageError("--checkpoint-every must be a positive number of tau");
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot create the checkpoint directory: {}", dir_, ec.message()));
  // The first multiple of `every` strictly after the start (a restored run
  // does not rewrite the checkpoint it started from).
  const double tolerance = 1e-12 * std::max(1.0, std::abs(start_time));
  next_due_ = (std::floor((start_time + tolerance) / every_) + 1) * every_;
}

std::string Checkpointer::after_step(const RunModel& model) {
  const double t = model.time();
  if (t < next_due_ - 1e-12 * std::max(1.0, std::abs(next_due_))) return "";
  const std::string path = write(model);
  while (next_due_ <= t + 1e-12 * std::max(1.0, std::abs(t))) next_due_ += every_;
  return path;
}

std::string Checkpointer::write(const RunModel& model) {
  const std::string path = fmt::format("{}/checkpoint_step{:09d}_t{:.4f}.h5", dir_, model.continuum().steps(),
                                       model.time());
  if (path == last_path_) return path;  // this very step is already on disk
  const auto start = Clock::now();
  Checkpoint c{.scene_toml = scene_toml_, .grid = model.continuum().grid(), .state = model.capture()};
  const double captured = seconds_since(start);
  const std::uintmax_t bytes = write_checkpoint(path, c);
  logger("io")->info("checkpoint {} at t = {:.6g} tau (step {}): {:.1f} kB, {:.1f} ms ({:.1f} ms capture)", path,
                     model.time(), model.continuum().steps(), bytes / 1e3, 1e3 * seconds_since(start),
                     1e3 * captured);
  ++written_;
  last_path_ = path;
  return path;
}

RestoredRun restore_run(const std::string& path, const std::vector<std::string>& overrides) {
  const auto start = Clock::now();
  Checkpoint c = read_checkpoint(path);
  const std::string source = path + ":/scene";
  Scene scene;
  try {
    scene = parse_scene(c.scene_toml, source);
  } catch (const ConfigError& e) {
    throw DataError(fmt::format("{}: the stored scene does not load: {}", path, e.what()));
  }
  if (!overrides.empty()) {
    const Scene changed = parse_scene(c.scene_toml, source, overrides);  // a bad --set is a ConfigError as usual
    const std::vector<std::string> keys = changed_keys(scene_to_toml(scene), scene_to_toml(changed));
    if (!keys.empty()) {
      std::string list;
      for (const std::string& k : keys) list.append("\n  ").append(k);
      throw UsageError(fmt::format(
          "--set would change the scene of the restored checkpoint {}:{}\na restored run continues the stored scene "
          "(its state was computed with it); change boundaries with commands or --schedule, or start a new run "
          "from a scene file",
          path, list));
    }
  }
  const Grid expected = Grid::for_container(scene.container.width, scene.container.depth, scene.container.height,
                                            scene.grid.h, scene.grid.y_layers > 0 ? scene.grid.y_layers : 1);
  if (expected.nx != c.grid.nx || expected.ny != c.grid.ny || expected.nz != c.grid.nz || expected.h != c.grid.h ||
      expected.hy != c.grid.hy)
    throw DataError(fmt::format("{}: scene mismatch: the stored grid is {} x {} x {} (h = {}, hy = {}), the stored "
                                "scene makes {} x {} x {} (h = {}, hy = {})",
                                path, c.grid.nx, c.grid.ny, c.grid.nz, c.grid.h, c.grid.hy, expected.nx, expected.ny,
                                expected.nz, expected.h, expected.hy));
  RestoredRun run;
  try {
    run.model = restore_run_model(scene, c.state);
  } catch (const DataError& e) {
    throw DataError(fmt::format("{}: scene mismatch: {}", path, e.what()));
  }
  run.scene = std::move(scene);
  const ContinuumSolver& s = run.model->continuum();
  logger("io")->info(
      "restored {} in {:.1f} ms: t = {:.6g} tau, step {}, orifice {} (width {:g} d), push speed {:g}, plate {:g} d{}",
      path, 1e3 * seconds_since(start), s.time(), s.steps(), s.orifice_open() ? "open" : "closed",
      s.state().orifice_width, s.push_speed(), s.plate_height(),
      run.model->coupled() ? fmt::format(", {} particles, {} discharged", run.model->particles_in(),
                                         run.model->discharged())
                           : "");
  return run;
}

}  // namespace granflow
