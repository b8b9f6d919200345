// stress_random_boundaries: the stability suite's long run (issue 4, part 2),
// on demand (built with the tests, not run by ctest; docs/stability.md).
// A small coupled silo with recycling under a seeded random sequence of
// boundary commands (tests/physics/random_boundary_run.hh) for --steps
// continuum steps; prints the figures and exits 0 if every check held, 1 if
// one failed (the message says which, where and when), 64 on a bad option.
//
// Example (the full run, ~1e6 steps):
//   build/tests/stress_random_boundaries --steps 1000000 --seed 2026
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "random_boundary_run.hh"

int main(int argc, char** argv) {
  CLI::App app{"Long coupled run under random boundary commands; checks NaN, phi range, particles, energy."};
  long steps = 1000000;
  std::uint64_t seed = 2026;
  app.add_option("--steps", steps, "Continuum steps to run")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Seed of the command sequence")->capture_default_str();
  app.footer("Example: stress_random_boundaries --steps 1000000 --seed 2026");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 64;
  }
  try {
    const granflow::test::RandomRunReport r = granflow::test::random_boundary_run(steps, seed);
    std::printf("%s\n", granflow::test::describe(r).c_str());
    if (!r.failure.empty()) {
      std::printf("FAILED: %s\n", r.failure.c_str());
      return 1;
    }
    if (r.steps < steps) {
      std::printf("FAILED: stopped after %ld of %ld steps\n", r.steps, steps);
      return 1;
    }
    std::printf("OK\n");
    return 0;
  } catch (const std::exception& e) {
    std::printf("FAILED: %s\n", e.what());
    return 70;
  }
}
