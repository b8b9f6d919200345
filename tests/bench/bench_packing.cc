// Packing generator cost: the W40 reference silo (40 x 8 filled to 42.2 d,
// ~14.8k particles) and the seed silo (150 x 8 filled to 60 d, ~79k), one
// generation each (no cache). Counters: particles, bulk phi, max overlap.
#include <benchmark/benchmark.h>

#include "model/packing/packing_generator.hh"
#include "model/packing/packing_metrics.hh"

namespace granflow {
namespace {

void generate(benchmark::State& state, double width, double fill_height) {
  PackingRequest q;
  q.width = width, q.depth = 8, q.fill_height = fill_height;
  Particles p;
  for (auto _ : state) {
    p = generate_packing(q);
    benchmark::DoNotOptimize(p.x.data());
  }
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["bulk_phi"] = packing_fraction(p, {width, 8}, {5, width - 5, 5, fill_height - 5});
  state.counters["max_overlap"] = max_overlap(p, {width, 8});
}

void BM_PackingW40(benchmark::State& state) { generate(state, 40, 42.2); }
void BM_PackingSilo150(benchmark::State& state) { generate(state, 150, 60); }

BENCHMARK(BM_PackingW40)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_PackingSilo150)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace granflow

BENCHMARK_MAIN();
