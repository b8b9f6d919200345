// Stale shared-memory cleanup on a private directory: only segments whose
// lock file nobody holds and that are older than the age guard go.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dds/shm_cleanup.hh"
#include "support/temp_dir.hh"

namespace fs = std::filesystem;

namespace {

/// A segment and its lock file in `dir`, the lock file `age` old.
void make_segment(const std::string& dir, const std::string& name, std::chrono::seconds age) {
  std::ofstream(dir + "/" + name) << "segment";
  std::ofstream(dir + "/" + name + "_el");
  fs::last_write_time(dir + "/" + name + "_el", fs::file_time_type::clock::now() - age);
}

}  // namespace

TEST(ShmCleanup, RemovesOnlyOldUnlockedSegments) {
  granflow::test::TempDir tmp;
  const std::string d = tmp.path();
  make_segment(d, "fastrtps_0123456789abcdef", std::chrono::seconds(60));  // stale
  make_segment(d, "fastrtps_aaaaaaaaaaaaaaaa", std::chrono::seconds(60));  // held below: live
  make_segment(d, "fastrtps_bbbbbbbbbbbbbbbb", std::chrono::seconds(0));   // too young to judge
  make_segment(d, "fastrtps_port7411", std::chrono::seconds(60));          // a port: never touched
  std::ofstream(d + "/other_file_el");
  const int held = open((d + "/fastrtps_aaaaaaaaaaaaaaaa_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);

  const granflow::dds::ShmCleanup r = granflow::dds::clean_stale_shared_memory(d, 2.0);
  EXPECT_EQ(r.segments, 1);
  EXPECT_EQ(r.in_use, 2);
  EXPECT_FALSE(fs::exists(d + "/fastrtps_0123456789abcdef"));
  EXPECT_FALSE(fs::exists(d + "/fastrtps_0123456789abcdef_el"));
  EXPECT_TRUE(fs::exists(d + "/fastrtps_aaaaaaaaaaaaaaaa"));
  EXPECT_TRUE(fs::exists(d + "/fastrtps_bbbbbbbbbbbbbbbb"));
  EXPECT_TRUE(fs::exists(d + "/fastrtps_port7411"));
  EXPECT_TRUE(fs::exists(d + "/fastrtps_port7411_el"));
  EXPECT_TRUE(fs::exists(d + "/other_file_el"));
  close(held);
  EXPECT_EQ(granflow::dds::clean_stale_shared_memory(d + "/missing").segments, 0);  // no directory: nothing, no throw
}
