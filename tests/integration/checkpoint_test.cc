// Checkpoint and restart (issue 6, test 3): a run restored from a checkpoint
// continues bit for bit like the uninterrupted run. On a small coupled silo
// with a pushed plate and recycling, with a scripted boundary schedule
// (tests/integration/data/checkpoint_schedule.toml):
//   A  runs 0 -> T uninterrupted (its only checkpoint is the one at the end);
//   B  runs 0 -> T writing checkpoints every 1.23 tau (not frame times,
//      mid-schedule);
//   C  is a fresh process restored from B's first checkpoint, run to T;
// and the final checkpoints of A, B and C (every field, particle and counter)
// are compared byte for byte, as are B's and C's second checkpoints. The same
// again in this process: a restore into the model of this process continues
// like the process runs. Then bad checkpoints (exit 65), a --set that changes
// the scene on restore (exit 64), and checkpoints written while a run is
// SIGKILLed at seeded random moments, some mid-write (every file under a
// final name restores, a partial one only under its temporary name).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "cli/boundary_schedule.hh"
#include "run/checkpoints.hh"
#include "run/run_model.hh"
#include "integration/run_binaries.hh"
#include "io/checkpoint_file.hh"
#include "io/scene_file.hh"
#include "io/write_journal.hh"
#include "support/child_process.hh"
#include "support/h5_contents.hh"
#include "support/temp_dir.hh"
#include "support/write_journal_reader.hh"

namespace granflow {
namespace {

namespace fs = std::filesystem;
using test::granflow;

const std::string kScene = GRANFLOW_SOURCE_DIR "/config/tests/silo_push_recycle_small.toml";
const std::string kSchedule = GRANFLOW_SOURCE_DIR "/tests/integration/data/checkpoint_schedule.toml";
const std::string kW40 = GRANFLOW_SOURCE_DIR "/config/silo_w40.toml";
constexpr double kEnd = 3.0;         // T, tau
constexpr double kFrameEvery = 0.25;  // tau: the run lands on these times
constexpr double kCheckpointEvery = 1.23;

/// The checkpoint files of `dir`, sorted by name (= by step).
std::vector<std::string> checkpoints_in(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// Every dataset and attribute of two checkpoints byte for byte (but the
/// creation time); adds a failure naming the first few that differ.
void expect_same_bits(const std::string& a, const std::string& b) {
  SCOPED_TRACE(a + " vs " + b);
  const auto ca = test::h5_contents(a, {"created"}), cb = test::h5_contents(b, {"created"});
  ASSERT_GT(ca.size(), 30u) << "a checkpoint holds every array of the model";
  int differences = 0;
  for (const auto& [name, bytes] : ca) {
    auto it = cb.find(name);
    if (it == cb.end()) {
      ADD_FAILURE() << name << " missing in " << b;
      continue;
    }
    if (it->second.size() != bytes.size() || std::memcmp(it->second.data(), bytes.data(), bytes.size()) != 0)
      if (++differences <= 5) ADD_FAILURE() << name << " differs (" << bytes.size() << " bytes)";
  }
  EXPECT_EQ(differences, 0);
  EXPECT_EQ(ca.size(), cb.size());
}

/// Bitwise equality of two model states (the in-process comparison).
template <class T>
bool same(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
template <class T>
bool same_value(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
void expect_same_state(const ModelState& a, const ModelState& b) {
  const ContinuumState &x = a.continuum.fields, &y = b.continuum.fields;
  EXPECT_TRUE(same(x.velocity, y.velocity));
  EXPECT_TRUE(same(x.node_mass, y.node_mass));
  EXPECT_TRUE(same(x.stress, y.stress));
  EXPECT_TRUE(same(x.viscous_stress, y.viscous_stress));
  EXPECT_TRUE(same(x.phi, y.phi));
  EXPECT_TRUE(same(x.level_set, y.level_set));
  EXPECT_TRUE(same(x.fill, y.fill));
  EXPECT_TRUE(same(x.fluidity, y.fluidity));
  EXPECT_TRUE(same(a.continuum.plate_solid_fraction, b.continuum.plate_solid_fraction));
  EXPECT_TRUE(same_value(x.time, y.time)) << x.time << " vs " << y.time;
  EXPECT_EQ(x.step, y.step);
  EXPECT_TRUE(same_value(x.dt, y.dt));
  EXPECT_EQ(x.orifice_open, y.orifice_open);
  EXPECT_TRUE(same_value(x.orifice_width, y.orifice_width));
  EXPECT_TRUE(same_value(x.push_speed, y.push_speed));
  EXPECT_TRUE(same_value(x.plate_height, y.plate_height));
  EXPECT_TRUE(same_value(x.discharged_mass, y.discharged_mass));
  ASSERT_TRUE(a.discrete && b.discrete);
  const DiscreteState &p = *a.discrete, &q = *b.discrete;
  EXPECT_TRUE(same(p.particles.x, q.particles.x));
  EXPECT_TRUE(same(p.particles.y, q.particles.y));
  EXPECT_TRUE(same(p.particles.z, q.particles.z));
  EXPECT_TRUE(same(p.particles.diameter, q.particles.diameter));
  EXPECT_TRUE(same(p.particles.id, q.particles.id));
  EXPECT_TRUE(same(p.displacement, q.displacement));
  EXPECT_TRUE(same(p.unrelaxed_strain, q.unrelaxed_strain));
  EXPECT_EQ(p.steps_since_discrete, q.steps_since_discrete);
  EXPECT_TRUE(same_value(p.time_of_discrete, q.time_of_discrete));
  EXPECT_TRUE(same_value(p.max_node_displacement, q.max_node_displacement));
  EXPECT_EQ(p.discrete_steps, q.discrete_steps);
  EXPECT_EQ(p.discharged, q.discharged);
  EXPECT_EQ(p.discharge_record, q.discharge_record);
  EXPECT_TRUE(same_value(p.max_overlap, q.max_overlap));
  EXPECT_EQ(p.recycle_state, q.recycle_state);
  EXPECT_EQ(p.next_id, q.next_id);
}

/// granflow run on the test scene with the schedule (and `extra`).
test::ProcessResult run_scene(std::vector<std::string> extra) {
  std::vector<std::string> args{"run", "--duration", "3", "--frame-every", "0.25", "--schedule", kSchedule, "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  return granflow(args);
}

/// What `granflow run` does between frames, in this process: advance to the
/// next frame or schedule time, apply the commands due there; `after_step`
/// sees every step boundary.
void drive(RunModel& model, BoundarySchedule& schedule, double end, const std::function<void()>& after_step) {
  schedule.skip_before(model.time());
  schedule.apply_due(model.time(), model);
  const double start = model.time();
  long k = std::max(1L, long(std::floor(start / kFrameEvery)));
  while (k * kFrameEvery <= start + 1e-12 * std::max(1.0, start)) ++k;
  while (model.time() < end - 1e-12 * end) {
    const double t_frame = std::min(k * kFrameEvery, end);
    const double t = std::min(t_frame, schedule.next_time());
    model.advance_to(t, after_step);
    schedule.apply_due(t, model);
    if (t_frame <= t) ++k;
  }
}

TEST(Checkpoint, RestoredRunsMatchTheUninterruptedRunBitForBit) {
  test::TempDir tmp;
  const std::string a = tmp.file("A"), b = tmp.file("B"), c = tmp.file("C");
  // A: uninterrupted (a checkpoint interval past the end: only the final one).
  auto r = run_scene({kScene, "--checkpoint-every", "100", "--checkpoint-dir", a});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // B: checkpoints at the first steps past 1.23 and 2.46 tau, and at the end.
  r = run_scene({kScene, "--checkpoint-every", "1.23", "--checkpoint-dir", b});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ca = checkpoints_in(a), cb = checkpoints_in(b);
  ASSERT_EQ(ca.size(), 1u);
  ASSERT_EQ(cb.size(), 3u);
  const Checkpoint first = read_checkpoint(cb[0]);
  const double t_c = first.state.continuum.fields.time;
  EXPECT_GE(t_c, kCheckpointEvery);
  EXPECT_LT(t_c, kCheckpointEvery + 0.1);
  EXPECT_GT(std::fmod(t_c, kFrameEvery), 1e-6) << "the checkpoint is not at a frame time";
  // Mid-schedule: the orifice opened (t = 0.1) and the plate rises (0.3); the reversal (1.6) is yet to come.
  EXPECT_TRUE(first.state.continuum.fields.orifice_open);
  EXPECT_EQ(first.state.continuum.fields.orifice_width, 5.0);
  EXPECT_EQ(first.state.continuum.fields.push_speed, 0.3);
  EXPECT_GT(first.state.continuum.fields.plate_height, 0.2);

  // C: a fresh process from B's first checkpoint to T (checkpoints on the same times as B).
  r = run_scene({"--restore", cb[0], "--checkpoint-every", "1.23", "--checkpoint-dir", c});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto cc = checkpoints_in(c);
  ASSERT_EQ(cc.size(), 2u);  // at ~2.46 and at T
  EXPECT_EQ(fs::path(cc[0]).filename(), fs::path(cb[1]).filename()) << "same step and time";
  EXPECT_EQ(fs::path(cc[1]).filename(), fs::path(ca[0]).filename());
  expect_same_bits(cb[1], cc[0]);
  expect_same_bits(ca[0], cb[2]);  // writing checkpoints changes nothing
  expect_same_bits(ca[0], cc[1]);  // the restored process ends where A ends

  // Every piece of the state was exercised: particles left and were recycled, after the checkpoint too.
  const Checkpoint end = read_checkpoint(ca[0]);
  ASSERT_TRUE(end.state.discrete && first.state.discrete);
  EXPECT_EQ(end.state.continuum.fields.time, kEnd);
  EXPECT_FALSE(end.state.continuum.fields.orifice_open);
  EXPECT_GT(first.state.discrete->discharged, 0);
  EXPECT_GT(end.state.discrete->discharged, first.state.discrete->discharged);
  EXPECT_GT(end.state.discrete->next_id, first.state.discrete->next_id) << "recycled particles get new ids";
  EXPECT_NE(end.state.discrete->recycle_state, first.state.discrete->recycle_state);
  EXPECT_EQ(end.state.discrete->particles.x.size(), size_t(end.state.discrete->initial_count)) << "recycling keeps all";
  std::cout << "checkpoint at t = " << t_c << " tau (step " << first.state.continuum.fields.step << "), "
            << first.state.discrete->particles.x.size() << " particles, " << first.state.discrete->discharged
            << " discharged by then, " << end.state.discrete->discharged << " by T; " << fs::file_size(cb[0])
            << " bytes\n";

  // In this process: the model run to t_c, captured and written; restored from the file into a
  // fresh model of this process; both continued to T, and compared with each other and with A.
  const Scene scene = load_scene(kScene);
  auto model = make_run_model(scene);
  model->relax_to_equilibrium();
  BoundarySchedule schedule = BoundarySchedule::read(kSchedule);
  const std::string mine = tmp.file("in_process.h5");
  bool written = false;
  drive(*model, schedule, kEnd, [&] {
    if (!written && model->time() >= kCheckpointEvery) {
      write_checkpoint(mine, Checkpoint{scene_to_toml(scene), model->continuum().grid(), model->capture()});
      written = true;
    }
  });
  ASSERT_TRUE(written);
  const ModelState uninterrupted = model->capture();
  expect_same_bits(mine, cb[0]);  // the in-process checkpoint is the process's one

  RestoredRun restored = restore_run(mine);
  BoundarySchedule rest = BoundarySchedule::read(kSchedule);
  drive(*restored.model, rest, kEnd, {});
  const ModelState continued = restored.model->capture();
  {
    SCOPED_TRACE("in process: restored vs uninterrupted");
    expect_same_state(uninterrupted, continued);
  }
  {
    SCOPED_TRACE("in process vs the process run A");
    expect_same_state(uninterrupted, end.state);
  }
}

/// Writes a copy of `from` at `to` with the /scene toml attribute replaced by `scene`.
void rewrite_scene(const std::string& from, const std::string& to, const std::string& scene) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  H5::H5File f(to, H5F_ACC_RDWR);
  H5::Group g = f.openGroup("/scene");
  g.removeAttr("toml");
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  g.createAttribute("toml", type, H5::DataSpace(H5S_SCALAR)).write(type, scene);
}

TEST(Threads, OneAndTwoThreadsGiveTheSameBits) {
  // The same scheduled run (plate, recycling) with 1 and 2 worker threads: the
  // final checkpoints (every field, particle and counter) and the session
  // frames are equal byte for byte.
  test::TempDir tmp;
  const std::string one = tmp.file("one"), two = tmp.file("two");
  auto r = run_scene({kScene, "--threads", "1", "--checkpoint-every", "100", "--checkpoint-dir", one, "--out",
                      tmp.file("one.h5")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_scene({kScene, "--threads", "2", "--checkpoint-every", "100", "--checkpoint-dir", two, "--out",
                 tmp.file("two.h5")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto c1 = checkpoints_in(one), c2 = checkpoints_in(two);
  ASSERT_EQ(c1.size(), 1u);
  ASSERT_EQ(c2.size(), 1u);
  expect_same_bits(c1[0], c2[0]);
  const auto s1 = test::h5_contents(tmp.file("one.h5"), {"created"}), s2 = test::h5_contents(tmp.file("two.h5"), {"created"});
  ASSERT_GT(s1.size(), 5u);
  for (const auto& [name, bytes] : s1) {
    auto it = s2.find(name);
    ASSERT_NE(it, s2.end()) << name;
    EXPECT_TRUE(it->second == bytes) << name << " differs";
  }
}

TEST(Checkpoint, BadCheckpointsExit65WithAClearMessage) {
  test::TempDir tmp;
  const std::string dir = tmp.file("ckpt");
  // A continuum-alone checkpoint is enough to damage (and quick to make).
  auto r = granflow({"run", GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml", "--duration", "0.3",
                     "--checkpoint-every", "1", "--checkpoint-dir", dir, "-q", "--out", tmp.file("session.h5")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto files = checkpoints_in(dir);
  ASSERT_EQ(files.size(), 1u);
  const std::string good = files[0];
  // The good one restores (and a --set that restates a value is accepted).
  r = granflow({"run", "--restore", good, "--duration", "0.4", "-q", "--set", "orifice.open=false"});
  EXPECT_EQ(r.exit_code, 0) << r.err;

  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = tmp.write("truncated.h5", bytes.substr(0, bytes.size() / 2));
  const std::string text = tmp.write("text.h5", "this is not HDF5\n");
  const std::string scene_text = read_checkpoint(good).scene_toml;
  const std::string other_grid = tmp.file("other_grid.h5");
  std::string changed = scene_text;
  const size_t at = changed.find("\nh = 2.5");
  ASSERT_NE(at, std::string::npos) << scene_text;
  changed.replace(at, 8, "\nh = 2.0");
  rewrite_scene(good, other_grid, changed);
  const std::string coupled_scene = tmp.file("coupled_scene.h5");
  changed = scene_text;
  const size_t enabled = changed.find("enabled = false", changed.find("[discrete]"));  // not [dilatancy]
  ASSERT_NE(enabled, std::string::npos);
  changed.replace(enabled, 15, "enabled = true ");
  rewrite_scene(good, coupled_scene, changed);
  const std::string version = tmp.file("version.h5");
  fs::copy_file(good, version);
  {
    H5::H5File f(version, H5F_ACC_RDWR);
    H5::Group root = f.openGroup("/");
    root.removeAttr("format_version");
    const int v = 99;
    root.createAttribute("format_version", H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_INT, &v);
  }
  const std::string missing = tmp.file("missing.h5");
  fs::copy_file(good, missing);
  {
    H5::H5File f(missing, H5F_ACC_RDWR);
    f.unlink("/continuum/stress");
  }

  const std::vector<std::pair<std::string, std::string>> cases{
      {tmp.file("session.h5"), "not a granflow checkpoint"},
      {truncated, "truncated"},
      {text, "not an HDF5 file"},
      {other_grid, "scene mismatch"},
      {coupled_scene, "scene mismatch"},
      {version, "format_version 99"},
      {missing, "no dataset /continuum/stress"},
      {tmp.file("absent.h5"), "no such checkpoint"},
  };
  for (const auto& [file, message] : cases) {
    SCOPED_TRACE(file);
    r = granflow({"run", "--restore", file, "--duration", "1", "-q"});
    EXPECT_EQ(r.exit_code, 65) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  }

  // A --set that changes a key on restore is refused, naming it.
  r = granflow({"run", "--restore", good, "--duration", "1", "-q", "--set", "material.bulk_modulus=3000"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  EXPECT_NE(r.err.find("material.bulk_modulus"), std::string::npos) << r.err;
  // A scene file and --restore together: usage error.
  r = granflow({"run", GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml", "--restore", good});
  EXPECT_EQ(r.exit_code, 64) << r.err;
}

TEST(Checkpoint, KilledWhileWritingLeavesNoBrokenCheckpoint) {
  // kKills runs of silo_w40 (14,784 particles, ~0.7 MB per checkpoint) with a
  // checkpoint at every step, each SIGKILLed at a seeded random moment: the
  // writer journals each checkpoint before it starts and after the rename
  // (GRANFLOW_WRITE_JOURNAL, io/write_journal.hh), so the test knows whether
  // the kill landed mid-write. Every file under a final name must restore;
  // the one being written is at most a "*.tmp-<pid>" file (or, killed after
  // its rename, complete under its name); the newest one continues a run.
  constexpr int kKills = 5;
  std::mt19937 random(1217);
  std::uniform_real_distribution<double> moment(0.0, 0.5);  // s after the second checkpoint
  int mid_write = 0;
  for (int kill = 0; kill < kKills; ++kill) {
    SCOPED_TRACE(kill);
    const double delay = moment(random);
    test::TempDir tmp;
    const std::string dir = tmp.file("ckpt"), journal_path = tmp.file("journal");
    test::ChildProcess run({GRANFLOW_BIN, "run", kW40, "--duration", "50", "--checkpoint-every", "0.001",
                            "--checkpoint-dir", dir, "-q"},
                           {std::string(write_journal::kEnvironmentVariable) + "=" + journal_path});
    ASSERT_TRUE(test::wait_for_journal(journal_path, false, "checkpoint", 2, 60)) << run.err();
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    run.signal(SIGKILL);
    const std::optional<int> exit = run.wait_for(10);
    ASSERT_TRUE(exit) << "still running after SIGKILL";
    EXPECT_EQ(*exit, 128 + SIGKILL) << "the run ended by itself, not by the kill\n" << run.err();

    const auto journal = test::read_write_journal(journal_path);
    const test::JournalLine* last = journal.last("checkpoint");
    ASSERT_TRUE(last);
    const bool in_progress = last->begin;
    mid_write += in_progress;
    // Every checkpoint reported written is under its final name.
    for (const auto& line : journal.lines) {
      if (line.begin) continue;
      EXPECT_TRUE(fs::exists(line.path)) << line.path << " reported written, not there";
    }
    // Under a final name: only what was begun, and every one reads and checks whole.
    const auto files = checkpoints_in(dir);
    EXPECT_LE(long(files.size()), journal.begun("checkpoint"));
    EXPECT_GE(long(files.size()), journal.ended("checkpoint"));
    for (const std::string& f : files) {
      SCOPED_TRACE(f);
      EXPECT_NO_THROW(read_checkpoint(f));
    }
    // A partial file only under the temporary name, and only for the write in progress.
    const std::vector<std::string> partial = test::temporary_files(dir);
    if (in_progress) {
      EXPECT_LE(partial.size(), 1u);
      for (const std::string& p : partial)
        EXPECT_EQ(p, last->path + ".tmp-" + std::to_string(run.pid())) << "a temp file not of the write in progress";
    } else {
      EXPECT_TRUE(partial.empty()) << partial.front() << " left between writes";
    }
    // The newest under a final name continues (a real restore, a few steps).
    ASSERT_FALSE(files.empty());
    const Checkpoint newest = read_checkpoint(files.back());
    const double t = newest.state.continuum.fields.time;
    auto r = granflow({"run", "--restore", files.back(), "--duration", std::to_string(t + 0.02), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::cout << "kill " << kill << " at " << delay << " s after the second checkpoint: " << files.size()
              << " checkpoints under their names (" << journal.ended("checkpoint") << " reported written), "
              << partial.size() << " temp file(s); " << (in_progress ? "mid-write" : "between writes") << "\n";
  }
  std::cout << kKills << " kills, " << mid_write << " mid-write\n";
  EXPECT_GT(mid_write, 0) << "no kill landed while a checkpoint was being written";
}

}  // namespace
}  // namespace granflow

namespace granflow {
namespace {

TEST(Checkpoint, BadScheduleOrCheckpointDirIsAClearError) {
  test::TempDir tmp;
  const std::string column = GRANFLOW_SOURCE_DIR "/config/tests/column_small.toml";
  const std::vector<std::pair<std::string, std::string>> schedules{
      {"[[command]]\nt = -1\npush_speed = 0.1\n", "t must be a number >= 0"},
      {"[[command]]\nt = 1\npush_speed = 0.1\nspeed = 2\n", "unknown key 'speed'"},
      {"[[command]]\nt = 1\norifice = \"ajar\"\n", "orifice must be \"open\" or \"closed\""},
      {"[[command]]\nt = 1\n", "sets nothing"},
      {"[[command]]\norifice_width = 3\n", "no t"},
      {"[command]\nt = 1\n", "array of tables"},
      {"[[command]\n", "TOML syntax error"},
  };
  for (const auto& [text, message] : schedules) {
    SCOPED_TRACE(text);
    const std::string file = tmp.write("schedule.toml", text);
    const auto r = granflow({"run", column, "--duration", "0.1", "-q", "--schedule", file});
    EXPECT_EQ(r.exit_code, 78) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("schedule.toml:"), std::string::npos) << "names the file and line: " << r.err;
  }
  // A checkpoint directory that cannot be made (under a regular file): an I/O error, exit 74.
  const std::string file = tmp.write("plain", "x");
  const auto r = granflow({"run", column, "--duration", "0.1", "-q", "--checkpoint-every", "0.05", "--checkpoint-dir",
                           file + "/ckpt"});
  EXPECT_EQ(r.exit_code, 74) << r.err;
  EXPECT_NE(r.err.find("cannot create the checkpoint directory"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace granflow
