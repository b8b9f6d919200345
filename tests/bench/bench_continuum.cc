// Benchmark of the continuum step on the shipped scenes: wall time per step,
// per cell-step, and simulated tau per wall second (the real-time margin).
// Not part of the default test suite; run
//   build/tests/bench_continuum --benchmark_counters_tabular=true
// from the repository root (it reads config/*.toml).
#include <benchmark/benchmark.h>

#include "io/scene_file.hh"
#include "model/continuum/continuum_solver.hh"

namespace granflow {
namespace {

/// Runs `scene` (relaxed first, outside the timing) in chunks of 1 tau.
void run_scene(benchmark::State& state, const std::string& path, std::vector<std::string> overrides) {
  const Scene scene = load_scene(path, overrides);
  ContinuumSolver solver(scene);
  solver.relax_to_equilibrium();
  const long steps_before = solver.steps();
  const double time_before = solver.time();
  double cg_iterations = 0;  // of the nonlocal fluidity solve, summed over the steps
  for (auto _ : state) {
    const double until = solver.time() + 1.0;
    while (solver.time() < until - 1e-12 * until) {
      solver.step(until);
      cg_iterations += solver.fluidity_report().iterations;
    }
  }
  const double steps = double(solver.steps() - steps_before);
  const double cells = double(solver.grid().cells());
  state.counters["cells"] = cells;
  state.counters["steps"] = steps;
  state.counters["cg_per_step"] = cg_iterations / steps;
  state.counters["tau_per_s"] = benchmark::Counter(solver.time() - time_before, benchmark::Counter::kIsRate);
  state.counters["ns_per_cell_step"] =
      benchmark::Counter(steps * cells * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SiloSeed(benchmark::State& state) {
  run_scene(state, "config/silo_seed.toml", {"grid.h=" + std::to_string(2.5 / double(state.range(0)))});
}
BENCHMARK(BM_SiloSeed)->Arg(1)->Arg(2)->Arg(4)->ArgName("refine")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SiloSeedLocal(benchmark::State& state) { run_scene(state, "config/silo_seed.toml", {"material.rheology=\"local\""}); }
BENCHMARK(BM_SiloSeedLocal)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PushSeed(benchmark::State& state) { run_scene(state, "config/push_seed.toml", {}); }
BENCHMARK(BM_PushSeed)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace granflow

BENCHMARK_MAIN();
