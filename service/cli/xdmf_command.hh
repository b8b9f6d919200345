// `granflow xdmf`: writes the XDMF sidecar of a session file (io/xdmf_sidecar.hh)
// so ParaView opens it in one step (docs/cli.md, docs/session.md).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace granflow {

/// Options of `granflow xdmf`.
struct XdmfOptions {
  std::string session;  ///< session file (HDF5)
  std::string out;      ///< XDMF file to write; empty: SESSION.xdmf beside the session
};

/// Adds the `xdmf` subcommand to `app`, filling `options` when parsed.
CLI::App* add_xdmf_command(CLI::App& app, XdmfOptions& options);

/// Runs it: returns 0. Throws DataError (not a readable session: exit 65),
/// OutputError (the sidecar cannot be written: exit 74), UsageError (it would
/// overwrite the session).
int xdmf_command(const XdmfOptions& options);

}  // namespace granflow
