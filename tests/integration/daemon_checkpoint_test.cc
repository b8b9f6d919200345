// granflowd --restore (issue 6): a daemon started from a checkpoint that
// `granflow run` wrote mid-schedule starts at the checkpoint's sim time, with
// its boundary state (orifice, width, push speed, plate height) and counters
// (continuum steps, discharged), as BoundaryState and Status say over DDS;
// with --checkpoint-every it writes a checkpoint when stopped, which carries
// on from there. Real processes, private network namespace (deploy/netns-launch).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>

#include "integration/daemon_client.hh"
#include "io/checkpoint_file.hh"
#include "support/dds_domains.hh"
#include "support/process.hh"
#include "support/temp_dir.hh"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> checkpoints_in(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(DaemonCheckpoint, RestoreStartsAtTheCheckpointsTimeAndBoundaryState) {
  granflow::test::TempDir tmp;
  const std::string made = tmp.file("made"), stopped = tmp.file("stopped");
  // The coupled test silo to ~1.23 tau: plate rising at 0.3 d/tau, orifice open 5 d, particles leaving.
  const auto r = granflow::test::run_process(
      {GRANFLOW_BIN, "run", GRANFLOW_SOURCE_DIR "/config/tests/silo_push_recycle_small.toml", "--duration", "1.3",
       "--schedule", GRANFLOW_SOURCE_DIR "/tests/integration/data/checkpoint_schedule.toml", "--checkpoint-every",
       "1.23", "--checkpoint-dir", made, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto files = checkpoints_in(made);
  ASSERT_EQ(files.size(), 2u);  // ~1.23 and the end
  const granflow::Checkpoint ckpt = granflow::read_checkpoint(files[0]);
  const granflow::ContinuumState& f = ckpt.state.continuum.fields;
  ASSERT_TRUE(f.orifice_open);
  ASSERT_GT(f.plate_height, 0.0);
  ASSERT_TRUE(ckpt.state.discrete);
  ASSERT_GT(ckpt.state.discrete->discharged, 0) << "the test wants a counter that is not 0";

  // A slow pace (~0.1 tau per wall second) so the first samples are close to the checkpoint.
  const int domain = granflow::test::dds_domain::daemon_checkpoint_restore;
  std::vector<std::string> argv{GRANFLOWD_BIN,     "--restore",          files[0],       "--unit",
                                "silo",            "--domain",           std::to_string(domain),
                                "--pace",          "0.001",              "--status-hz",  "5",
                                "--checkpoint-every", "100",             "--checkpoint-dir", stopped};
  granflow::test::ChildProcess daemon(argv);
  granflow::test::DaemonClient client(domain, "silo");
  ASSERT_TRUE(client.wait_for_daemon()) << daemon.err();
  auto state = client.wait_state(20);
  auto status = client.wait_status(20);
  ASSERT_TRUE(state && status) << daemon.err();
  EXPECT_NE(daemon.err().find("restored"), std::string::npos) << daemon.err();
  EXPECT_EQ(daemon.err().find("initial equilibrium"), std::string::npos) << "a restore relaxes nothing";

  EXPECT_GE(state->sim_time(), f.time);
  EXPECT_LT(state->sim_time(), f.time + 1.0);
  EXPECT_TRUE(state->orifice_open());
  EXPECT_EQ(state->orifice_width(), f.orifice_width);
  EXPECT_EQ(state->push_speed(), f.push_speed);
  EXPECT_TRUE(state->has_plate());
  // The plate carries on from its height at the checkpoint at the commanded speed (z_max = 3 d is far).
  EXPECT_NEAR(state->plate_height(), f.plate_height + f.push_speed * (state->sim_time() - f.time), 1e-6);

  EXPECT_GE(status->sim_time(), f.time);
  EXPECT_LT(status->sim_time(), f.time + 1.0);
  EXPECT_GE(status->continuum_steps(), static_cast<uint64_t>(f.step));
  EXPECT_LT(status->continuum_steps(), static_cast<uint64_t>(f.step) + 100);
  EXPECT_GE(status->discrete_steps(), static_cast<uint64_t>(ckpt.state.discrete->discrete_steps));
  EXPECT_GE(status->discharged(), static_cast<uint64_t>(ckpt.state.discrete->discharged));
  EXPECT_EQ(status->particles(), ckpt.state.discrete->particles.x.size()) << "recycling keeps the count";
  EXPECT_NE(status->health(), "failed") << status->health_message();

  // Stopped: one checkpoint, later than the restored one, on the same boundary state.
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait_for(20), 0) << daemon.err();
  const auto last = checkpoints_in(stopped);
  ASSERT_EQ(last.size(), 1u) << daemon.err();
  const granflow::Checkpoint after = granflow::read_checkpoint(last[0]);
  EXPECT_GE(after.state.continuum.fields.step, f.step);
  EXPECT_GE(after.state.continuum.fields.time, f.time);
  EXPECT_EQ(after.state.continuum.fields.push_speed, f.push_speed);
  EXPECT_EQ(after.scene_toml, ckpt.scene_toml);
}

TEST(DaemonCheckpoint, BadCheckpointExits65) {
  granflow::test::TempDir tmp;
  const std::string bad = tmp.write("bad.h5", "not HDF5 at all\n");
  granflow::test::ChildProcess daemon({GRANFLOWD_BIN, "--restore", bad, "--domain",
                                       std::to_string(granflow::test::dds_domain::daemon_checkpoint_restore)});
  EXPECT_EQ(daemon.wait_for(20), 65) << daemon.err();
  EXPECT_NE(daemon.err().find("not an HDF5 file"), std::string::npos) << daemon.err();
}

}  // namespace
