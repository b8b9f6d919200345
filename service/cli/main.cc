// granflow: headless batch runs of the granular-flow model.
//
// Subcommands: run (a headless batch run), scene (validate and print a scene),
// compare (a session against a DEM reference, docs/compare.md), plot (a frame's
// field as a PNG, docs/cli.md), xdmf (a session's ParaView sidecar, docs/session.md).
//
// Example run (the drainage seed scene for 20 tau, a narrower orifice, recorded):
//   build/bin/granflow run config/silo_seed.toml --duration 20 --set orifice.width=6.5
//       --out silo_seed.h5 --summary-json silo_seed.json     (one line)
//   h5ls -r silo_seed.h5
//
// Errors are exceptions caught once here and mapped to sysexits codes
// (model/errors.hh): 64 usage, 65 bad data file, 70 numerical failure, 74 output,
// 78 config; 128 + signal if interrupted.
#include <cstdio>
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "cli/compare_command.hh"
#include "run/logging.hh"
#include "cli/plot_command.hh"
#include "cli/run_command.hh"
#include "cli/scene_command.hh"
#include "cli/xdmf_command.hh"
#include "io/hdf5_abandon.hh"
#include "model/errors.hh"

namespace {

/// Logs each line of an error message (a scene can have several problems).
void report(const std::exception& e) {
  std::istringstream lines(e.what());
  for (std::string line; std::getline(lines, line);) granflow::logger("cli")->error("{}", line);
}

/// Keeps freed heap memory for reuse instead of returning it to the system at
/// once: zlib allocates and frees ~0.3 MB per compressed chunk, and trimming the
/// heap each time made recording a frame 7x slower (page faults).
void tune_allocator() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_TOP_PAD, 4 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  tune_allocator();
  CLI::App app{"granflow: headless batch runs of the granflow granular-flow model (DEM units: d, tau)."};
  app.set_version_flag("--version", GRANFLOW_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'granflow SUBCOMMAND --help' for the options of a subcommand.");

  granflow::RunOptions run;
  CLI::App* run_cmd = granflow::add_run_command(app, run);
  granflow::SceneOptions scene;
  CLI::App* scene_cmd = granflow::add_scene_command(app, scene);
  granflow::CompareOptions compare;
  CLI::App* compare_cmd = granflow::add_compare_command(app, compare);
  granflow::PlotOptions plot;
  CLI::App* plot_cmd = granflow::add_plot_command(app, plot);
  granflow::XdmfOptions xdmf;
  CLI::App* xdmf_cmd = granflow::add_xdmf_command(app, xdmf);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, the version, or the error
    return rc == 0 ? 0 : 64;
  }

  int rc = 64;
  try {
    if (run_cmd->parsed()) rc = granflow::run_command(run);
    else if (scene_cmd->parsed()) rc = granflow::scene_command(scene);
    else if (compare_cmd->parsed()) rc = granflow::compare_command(compare);
    else if (plot_cmd->parsed()) rc = granflow::plot_command(plot);
    else if (xdmf_cmd->parsed()) rc = granflow::xdmf_command(xdmf);
  } catch (const granflow::Interrupted& e) {
    report(e);
    rc = 128 + e.signal;
  } catch (const std::exception& e) {
    report(e);
    rc = granflow::exit_code(e);
  }
  // A file whose close failed is leaked, and HDF5's cleanup at exit would retry it (io/hdf5_abandon.hh).
  granflow::exit_without_hdf5_cleanup_if_leaked(rc, [] { spdlog::shutdown(); });
  return rc;
}
