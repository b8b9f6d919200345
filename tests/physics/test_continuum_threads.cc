// The continuum's loops over cells and nodes on a worker pool
// (ContinuumSolver::set_pool, heavy and light loops alike) give the serial
// bits: the seed silo relaxed to its initial equilibrium (same steps, same
// residual) and then drained for 150 steps (orifice open, both rheologies,
// plane strain and 3 y layers) holds exactly the same velocity, stress,
// viscous stress, phi, level set, fill and fluidity with 2 and 3 threads as
// on the calling thread alone.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/scene_file.hh"
#include "model/continuum/continuum_solver.hh"
#include "model/worker_pool.hh"

namespace granflow {
namespace {

struct Drained {
  EquilibriumReport equilibrium;
  ContinuumState state;
};

Drained drain(const std::string& rheology, int y_layers, int threads) {
  Scene scene = load_scene(GRANFLOW_SOURCE_DIR "/config/silo_seed.toml",
                           {"material.rheology=\"" + rheology + "\"", "grid.y_layers=" + std::to_string(y_layers),
                            "discrete.enabled=false"});
  ContinuumSolver solver(scene);
  WorkerPool pool(threads);
  // Every loop on the pool: the seed's 1,680 cells are below the default threshold.
  if (threads > 1) solver.set_pool(&pool, 0);
  const EquilibriumReport equilibrium = solver.relax_to_equilibrium();
  solver.set_orifice_open(true);
  for (int n = 0; n < 150; ++n) solver.step();
  return {equilibrium, solver.state()};
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_serial_bits(const std::string& rheology, int y_layers) {
  const Drained serial_run = drain(rheology, y_layers, 1);
  const ContinuumState& serial = serial_run.state;
  for (int threads : {2, 3}) {
    const Drained threaded_run = drain(rheology, y_layers, threads);
    const ContinuumState& threaded = threaded_run.state;
    EXPECT_EQ(serial_run.equilibrium.steps, threaded_run.equilibrium.steps) << threads << " threads";
    EXPECT_EQ(serial_run.equilibrium.residual, threaded_run.equilibrium.residual) << threads << " threads";
    EXPECT_TRUE(same_bits(serial.velocity, threaded.velocity)) << threads << " threads: velocity";
    EXPECT_TRUE(same_bits(serial.stress, threaded.stress)) << threads << " threads: stress";
    EXPECT_TRUE(same_bits(serial.viscous_stress, threaded.viscous_stress)) << threads << " threads: viscous stress";
    EXPECT_TRUE(same_bits(serial.phi, threaded.phi)) << threads << " threads: phi";
    EXPECT_TRUE(same_bits(serial.level_set, threaded.level_set)) << threads << " threads: level set";
    EXPECT_TRUE(same_bits(serial.fill, threaded.fill)) << threads << " threads: fill";
    EXPECT_TRUE(same_bits(serial.fluidity, threaded.fluidity)) << threads << " threads: fluidity";
    EXPECT_EQ(serial.discharged_mass, threaded.discharged_mass) << threads << " threads";
  }
}

TEST(ContinuumThreads, NonlocalPlaneStrainGivesTheSerialBits) { expect_serial_bits("nonlocal", 1); }
TEST(ContinuumThreads, LocalPlaneStrainGivesTheSerialBits) { expect_serial_bits("local", 1); }
TEST(ContinuumThreads, Nonlocal3DGivesTheSerialBits) { expect_serial_bits("nonlocal", 3); }

}  // namespace
}  // namespace granflow
