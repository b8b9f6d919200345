#include "run/threads_option.hh"

#include <string>

#include "model/worker_pool.hh"

namespace granflow {

CLI::Option* add_threads_option(CLI::App& app, int& threads) {
  threads = WorkerPool::hardware_threads();
  return app.add_option("--threads", threads, "Worker threads of the model (1.." + std::to_string(kMaxThreads) +
                                                  "; the results are the same for any count)")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxThreads));
}

}  // namespace granflow
