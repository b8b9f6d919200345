// io/hdf5_abandon.hh: a file whose close fails is leaked, never closed again,
// and the process ends without HDF5's cleanup retrying it (HDF5 1.10 crashed
// there). In a child process under a file-size limit (RLIMIT_FSIZE, as a full
// disk): the close must write metadata still in HDF5's cache past the limit.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <H5Cpp.h>

#include "io/hdf5_abandon.hh"
#include "io/hdf5_errors.hh"
#include "support/forked.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

/// Child: a file with metadata only in HDF5's cache, the limit set at the
/// file's size on disk, then close_hdf5_file().
/// Exit codes: 0 the close failed, the file was leaked and the process marked;
/// 1 the close did not fail; 2 it failed without the leak or the mark.
int close_past_the_limit(const std::string& path) {
  std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  install_hdf5_error_handler();
  auto file = std::make_unique<H5::H5File>(path, H5F_ACC_TRUNC);
  file->flush(H5F_SCOPE_GLOBAL);
  // New groups: their headers are allocated past the end of the file on disk
  // and stay in HDF5's metadata cache until the close writes them.
  for (int g = 0; g < 64; ++g) file->createGroup("/group_" + std::to_string(g));
  const rlimit limit{rlim_t(std::filesystem::file_size(path)), RLIM_INFINITY};
  ::setrlimit(RLIMIT_FSIZE, &limit);
  int code = 1;
  try {
    close_hdf5_file(file);
  } catch (const H5::Exception&) {
    code = (!file && hdf5_files_leaked()) ? 0 : 2;
  }
  // A leaked file ends the process here, before HDF5's cleanup at exit.
  exit_without_hdf5_cleanup_if_leaked(code);
  return code;
}

TEST(Hdf5Abandon, AFileWhoseCloseFailsIsLeakedAndTheProcessEndsWithoutACrash) {
  test::TempDir tmp;
  const std::string path = tmp.file("limited.h5");
  // With exit handlers: HDF5's cleanup runs unless the process skips it.
  const int code = test::run_forked([&] { return close_past_the_limit(path); }, test::ChildExit::with_exit_handlers);
  EXPECT_EQ(code, 0) << "1: the close did not fail, 2: no leak or no mark, 128 + n: killed by signal n";
}

TEST(Hdf5Abandon, NothingLeakedIsNothingToSkip) {
  // A healthy file closes, leaks nothing, and the exit helper returns.
  test::TempDir tmp;
  auto file = std::make_unique<H5::H5File>(tmp.file("fine.h5"), H5F_ACC_TRUNC);
  close_hdf5_file(file);
  EXPECT_TRUE(file != nullptr);
  EXPECT_FALSE(hdf5_files_leaked());
  exit_without_hdf5_cleanup_if_leaked(3);  // returns: nothing was leaked in this process
  SUCCEED();
}

}  // namespace
}  // namespace granflow
