#include "cli/xdmf_command.hh"

#include <chrono>

#include "run/logging.hh"
#include "io/xdmf_sidecar.hh"

namespace granflow {

CLI::App* add_xdmf_command(CLI::App& app, XdmfOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "xdmf", "Write the XDMF sidecar of a session file (SESSION.xdmf + SESSION.xdmf.h5) to open it in ParaView.");
  cmd->add_option("session", o.session, "Session file (HDF5, from granflow run --out or granflowd --record)")
      ->required();
  cmd->add_option("-o,--out", o.out,
                  "XDMF file to write (its companion OUT.h5 goes beside it); default: SESSION.xdmf beside the session")
      ->type_name("OUT.xdmf");
  cmd->footer(
      "The session file is only read. Exit codes: 65 not a readable session file (not HDF5, truncated,\n"
      "no frames), 74 the sidecar cannot be written.\n"
      "Example:\n"
      "  granflow run config/silo_w40.toml --duration 5 --out w40.h5 --particles-every 0.5   (writes w40.xdmf too)\n"
      "  granflow xdmf w40.h5 -o /tmp/w40.xdmf\n"
      "  paraview /tmp/w40.xdmf      (reader: XDMF Reader, or either Xdmf3 reader)");
  return cmd;
}

int xdmf_command(const XdmfOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const XdmfSidecar s = write_xdmf_sidecar(o.session, o.out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  logger("io")->info("wrote {} and {} ({} frames, {} particle snapshots, {:.3g} MB) in {:.3g} s", s.xdmf_path,
                     s.companion_path, s.frames, s.snapshots, double(s.bytes) / 1e6, seconds);
  return 0;
}

}  // namespace granflow
