// Benchmark of the coupled model on the shipped scenes: simulated tau per wall
// second, and the cost of the discrete step per particle. BM_Push compares
// skipping particles at rest (discrete.skip_rest) with moving all of them.
// Not part of the default test suite; run from the repository root:
//   build/tests/bench_coupled --benchmark_counters_tabular=true
// (generated packings come from the packing cache after the first run).
#include <benchmark/benchmark.h>

#include "io/packing_cache.hh"
#include "io/scene_file.hh"
#include "model/coupled_model.hh"

namespace granflow {
namespace {

/// Runs the scene in chunks of 1 tau after its initial equilibrium (untimed).
void run_scene(benchmark::State& state, const std::string& path, const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(path, overrides);
  CoupledModel model(scene, initial_packing(scene, default_packing_cache_dir()));
  model.relax_to_equilibrium();
  const double t0 = model.time();
  const long d0 = model.discrete_steps();
  double discrete_seconds = 0, particle_steps = 0, active_steps = 0;
  for (auto _ : state) {
    const double before = model.discrete_timings().total();
    const long steps_before = model.discrete_steps();
    model.advance_to(model.time() + 1.0);
    discrete_seconds += model.discrete_timings().total() - before;
    particle_steps += double(model.discrete_steps() - steps_before) * double(model.particles().size());
    active_steps += double(model.discrete_steps() - steps_before) * double(model.last_active());
  }
  state.counters["particles"] = double(model.particles().size());
  state.counters["discrete_steps"] = double(model.discrete_steps() - d0);
  state.counters["tau_per_s"] = benchmark::Counter(model.time() - t0, benchmark::Counter::kIsRate);
  state.counters["active_frac"] = particle_steps > 0 ? active_steps / particle_steps : 0;
  state.counters["ns_per_particle_step"] = particle_steps > 0 ? 1e9 * discrete_seconds / particle_steps : 0;
}

void BM_SiloW40(benchmark::State& state) { run_scene(state, "config/silo_w40.toml", {}); }
BENCHMARK(BM_SiloW40)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

void BM_Push(benchmark::State& state) {
  run_scene(state, "config/push_seed.toml", {state.range(0) ? "discrete.skip_rest=true" : "discrete.skip_rest=false"});
}
BENCHMARK(BM_Push)->Arg(1)->Arg(0)->ArgName("skip_rest")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

void BM_SiloSeed(benchmark::State& state) { run_scene(state, "config/silo_seed.toml", {}); }
BENCHMARK(BM_SiloSeed)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
}  // namespace granflow

BENCHMARK_MAIN();
