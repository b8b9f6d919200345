// --threads N: the model's worker threads, one option for `granflow run` and
// granflowd (both step a RunModel). Default: all cores; results have the same
// bits for any count (model/worker_pool.hh).
#pragma once

#include <CLI/CLI.hpp>

namespace granflow {

/// Largest accepted --threads.
inline constexpr int kMaxThreads = 256;

/// Adds --threads to `app`, writing `threads` (set to the default, all cores, here).
CLI::Option* add_threads_option(CLI::App& app, int& threads);

}  // namespace granflow
