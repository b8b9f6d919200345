// Benchmark of the discrete step's kernels: one relaxation sweep (cell-list
// build + overlap pass + Jacobi update) and one deposition, per particle, on a
// jittered FCC packing at phi ~0.6 with small overlaps (up to ~0.15 d):
// ~14k particles fill a 40 x 8 d silo to 40 d (silo150 = 0), ~90k the
// 150 x 8 d one to 70 d (silo150 = 1). Rates are per CPU second. Not part of the default test suite; run
//   build/tests/bench_discrete --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "model/discrete/deposition.hh"
#include "model/grid.hh"
#include "model/discrete/overlap_relaxation.hh"
#include "model/discrete/pair_list.hh"
#include "model/worker_pool.hh"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDepth = 8.0;

/// FCC at packing fraction phi in width x depth x height, centres jittered by
/// up to `jitter` per axis, diameters 0.95..1.05 (fixed seed): small overlaps.
Particles jittered_packing(double width, double height, double phi, double jitter) {
  const double edge = std::cbrt(4 * (kPi / 6) / phi);
  const int nx = int(std::lround(width / edge)), ny = int(std::lround(kDepth / edge));
  const double sx = width / nx, sy = kDepth / ny, sz = 4 * (kPi / 6) / (phi * sx * sy);
  const int nz = int(height / sz);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1), diameter(0.95, 1.05);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  Particles p;
  p.reserve(size_t(4) * nx * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& b : basis) {
          const double y = (j + b[1] + 0.25) * sy + jitter * u(rng);
          p.add((i + b[0] + 0.25) * sx + jitter * u(rng), y - kDepth * std::floor(y / kDepth),
                (k + b[2] + 0.25) * sz + jitter * u(rng), diameter(rng), std::int64_t(p.size()));
        }
  return p;
}

/// Container widths: 40 d and 150 d.
double width_of(const benchmark::State& state) { return state.range(0) == 0 ? 40.0 : 150.0; }
/// Fill heights: 40 d in the 40 d silo (~14k particles), 70 d in the 150 d one (~90k).
double fill_of(const benchmark::State& state) { return state.range(0) == 0 ? 40.0 : 70.0; }

void BM_RelaxationSweep(benchmark::State& state) {
  const double width = width_of(state);
  Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  WallGeometry walls;
  walls.width = width, walls.depth = kDepth;
  walls.orifice_open = true, walls.slot_x0 = width / 2 - 3, walls.slot_x1 = width / 2 + 3;
  OverlapRelaxation relaxation(walls);
  RelaxationParams params;
  params.sweeps = 1;
  const OverlapMeasure start = relaxation.measure(p);
  const Particles initial = p;
  long sweeps = 0;
  for (auto _ : state) {
    // relax() with sweeps = 1 makes 2 passes (the sweep, then the measuring
    // pass for the report), each a cell-list build + overlap pass.
    const RelaxationReport r = relaxation.relax(p, params);
    benchmark::DoNotOptimize(r.badness_after);
    sweeps += 2;
    state.PauseTiming();
    p = initial;  // keep the overlaps of the benchmark state
    state.ResumeTiming();
  }
  state.counters["particles"] = double(p.size());
  state.counters["contacts"] = double(start.contacts);
  state.counters["max_overlap"] = start.max_overlap;
  state.counters["ns_per_particle_pass"] =
      benchmark::Counter(double(sweeps) * double(p.size()) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RelaxationSweep)->Arg(0)->Arg(1)->ArgName("silo150")->Unit(benchmark::kMillisecond);

void BM_RelaxationTenSweeps(benchmark::State& state) {
  const double width = width_of(state);
  Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  WallGeometry walls;
  walls.width = width, walls.depth = kDepth;
  OverlapRelaxation relaxation(walls);
  RelaxationParams params;
  params.sweeps = 10;
  const Particles initial = p;
  for (auto _ : state) {
    const RelaxationReport r = relaxation.relax(p, params);
    benchmark::DoNotOptimize(r.badness_after);
    state.PauseTiming();
    p = initial;
    state.ResumeTiming();
  }
  state.counters["particles"] = double(p.size());
  // 10 sweeps + 1 measuring pass per call.
  state.counters["ns_per_particle_sweep"] = benchmark::Counter(
      double(state.iterations()) * 11 * double(p.size()) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RelaxationTenSweeps)->Arg(0)->Arg(1)->ArgName("silo150")->Unit(benchmark::kMillisecond);

void BM_CellListBuild(benchmark::State& state) {
  const double width = width_of(state);
  const Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  CellList cells(width, kDepth);
  for (auto _ : state) {
    cells.build(p);
    benchmark::ClobberMemory();
  }
  state.counters["particles"] = double(p.size());
  state.counters["ns_per_particle"] = benchmark::Counter(double(state.iterations()) * double(p.size()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CellListBuild)->Arg(0)->Arg(1)->ArgName("silo150")->Unit(benchmark::kMillisecond);

void BM_PairListBuild(benchmark::State& state) {
  // The relaxation's neighbour list (skin 0.3, every particle listed), built
  // on one thread (the half list, transposed) or on a pool of two (row by row).
  const double width = width_of(state);
  const Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  PairList pairs(width, kDepth, 0.3);
  const int threads = int(state.range(1));
  WorkerPool pool(threads);
  for (auto _ : state) {
    pairs.build(p, {}, threads > 1 ? &pool : nullptr);
    benchmark::ClobberMemory();
  }
  state.counters["particles"] = double(p.size());
  state.counters["pairs_per_particle"] = double(pairs.pairs()) / double(p.size());
  state.counters["ns_per_particle"] = benchmark::Counter(double(state.iterations()) * double(p.size()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PairListBuild)->ArgsProduct({{0, 1}, {1, 2}})->ArgNames({"silo150", "threads"})->Unit(benchmark::kMillisecond);

void BM_Deposition(benchmark::State& state) {
  const double width = width_of(state);
  const Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  const Grid grid = Grid::for_container(width, kDepth, 75.0, 2.5, 1);
  std::vector<double> phi;
  for (auto _ : state) {
    deposit_volume_fraction(grid, p, phi);
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["particles"] = double(p.size());
  state.counters["ns_per_particle"] = benchmark::Counter(double(state.iterations()) * double(p.size()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Deposition)->Arg(0)->Arg(1)->ArgName("silo150")->Unit(benchmark::kMillisecond);

void BM_Interpolation(benchmark::State& state) {
  const double width = width_of(state);
  const Particles p = jittered_packing(width, fill_of(state), 0.6, 0.05);
  const Grid grid = Grid::for_container(width, kDepth, 75.0, 2.5, 1);
  std::vector<double> nodes(3 * grid.nodes(), 0.1);
  ParticleVectors out;
  for (auto _ : state) {
    interpolate_nodes(grid, nodes, p, out);
    benchmark::DoNotOptimize(out.x.data());
  }
  state.counters["particles"] = double(p.size());
  state.counters["ns_per_particle"] = benchmark::Counter(double(state.iterations()) * double(p.size()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Interpolation)->Arg(0)->Arg(1)->ArgName("silo150")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace granflow

BENCHMARK_MAIN();
