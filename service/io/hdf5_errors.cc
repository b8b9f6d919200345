#include "io/hdf5_errors.hh"

#include <utility>
#include <vector>

namespace granflow {

namespace {

thread_local std::string g_last_error;

struct StackText {
  std::vector<std::string> lines;  // outermost (the API call) first
};

herr_t collect(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* text = static_cast<StackText*>(data);
  std::string line = std::string(err->func_name ? err->func_name : "?") + ": " + (err->desc ? err->desc : "");
  char minor[256] = "";
  if (H5Eget_msg(err->min_num, nullptr, minor, sizeof minor) > 0) line += std::string(" (") + minor + ")";
  text->lines.push_back(line);
  return 0;
}

/// HDF5 calls this whenever an API call fails, with the error stack still intact.
herr_t capture(hid_t stack, void* /*client*/) {
  StackText text;
  H5Ewalk2(stack, H5E_WALK_DOWNWARD, collect, &text);
  if (text.lines.empty()) g_last_error = "unknown HDF5 error";
  else if (text.lines.size() == 1) g_last_error = text.lines.front();
  else g_last_error = text.lines.front() + ": " + text.lines.back();
  return 0;
}

}  // namespace

void install_hdf5_error_handler() {
  // The automatic error handler is per thread in a thread-safe HDF5 build
  // (Debian's), so each thread that calls HDF5 installs it once.
  thread_local bool installed = false;
  if (installed) return;
  installed = true;
  H5::Exception::dontPrint();
  H5Eset_auto2(H5E_DEFAULT, capture, nullptr);
}

std::string last_hdf5_error() { return g_last_error; }

void clear_hdf5_error() { g_last_error.clear(); }

void restore_hdf5_error(std::string text) { g_last_error = std::move(text); }

}  // namespace granflow
