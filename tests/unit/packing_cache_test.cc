// Packing cache: the second request hits the cache and gives the bitwise same
// packing; corrupt or mismatched cache files are regenerated; a scene's
// relative packing file is found beside the scene file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/packing_cache.hh"
#include "io/scene_file.hh"
#include "model/errors.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

PackingRequest tiny(std::uint64_t seed = 3) {
  PackingRequest q;
  q.width = 12, q.depth = 4, q.fill_height = 8, q.seed = seed;
  return q;
}

bool same(const Particles& a, const Particles& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.diameter == b.diameter && a.id == b.id;
}

TEST(PackingCache, SecondLoadHitsTheCache) {
  test::TempDir tmp;
  const std::string dir = tmp.file("cache/sub");  // created on demand
  bool hit = true;
  const Particles first = cached_packing(tiny(), dir, &hit);
  EXPECT_FALSE(hit);
  EXPECT_TRUE(std::filesystem::exists(packing_cache_file(tiny(), dir)));
  const Particles second = cached_packing(tiny(), dir, &hit);
  EXPECT_TRUE(hit);
  EXPECT_TRUE(same(first, second));
  EXPECT_GT(first.size(), 300u);
  // Another seed is another entry.
  cached_packing(tiny(4), dir, &hit);
  EXPECT_FALSE(hit);
  EXPECT_NE(packing_cache_file(tiny(4), dir), packing_cache_file(tiny(), dir));
}

TEST(PackingCache, CorruptFileIsRegenerated) {
  test::TempDir tmp;
  const Particles fresh = cached_packing(tiny(), tmp.path());
  const std::string file = packing_cache_file(tiny(), tmp.path());
  {  // flip one byte in the middle
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(file) / 2));
    f.put('\x5a');
  }
  bool hit = true;
  EXPECT_TRUE(same(cached_packing(tiny(), tmp.path(), &hit), fresh));
  EXPECT_FALSE(hit);
  cached_packing(tiny(), tmp.path(), &hit);  // rewritten: good again
  EXPECT_TRUE(hit);
  // Truncated and empty files too.
  std::filesystem::resize_file(file, 100);
  EXPECT_TRUE(same(cached_packing(tiny(), tmp.path(), &hit), fresh));
  EXPECT_FALSE(hit);
  std::filesystem::resize_file(file, 0);
  EXPECT_TRUE(same(cached_packing(tiny(), tmp.path(), &hit), fresh));
  EXPECT_FALSE(hit);
}

TEST(PackingCache, MismatchedFileIsRegenerated) {
  test::TempDir tmp;
  cached_packing(tiny(5), tmp.path());
  // Another request's valid file under this request's name.
  std::filesystem::copy_file(packing_cache_file(tiny(5), tmp.path()), packing_cache_file(tiny(), tmp.path()));
  bool hit = true;
  EXPECT_TRUE(same(cached_packing(tiny(), tmp.path(), &hit), generate_packing(tiny())));
  EXPECT_FALSE(hit);
}

TEST(PackingCache, DefaultDirectoryFromTheEnvironment) {
  ::setenv("GRANFLOW_CACHE", "/tmp/granflow-cache-test", 1);
  EXPECT_EQ(default_packing_cache_dir(), "/tmp/granflow-cache-test");
  ::unsetenv("GRANFLOW_CACHE");
  if (const char* home = std::getenv("HOME")) {
    EXPECT_EQ(default_packing_cache_dir(), std::string(home) + "/.cache/granflow");
  }
}

TEST(PackingCache, SceneWithARelativePackingFile) {
  test::TempDir tmp;
  std::filesystem::create_directories(tmp.file("scenes/packings"));
  tmp.write("scenes/packings/p.txt", "1 1 0.5 1\n5 2 0.5 1\n");
  const std::string scene_path = tmp.write(
      "scenes/s.toml",
      "[container]\nwidth = 10\ndepth = 4\nheight = 30\n[orifice]\ncenter = 5\nwidth = 2\n"
      "[material]\nfill_height = 10\n[packing]\nsource = \"packings/p.txt\"\n");
  const Scene s = load_scene(scene_path);
  EXPECT_EQ(s.packing.source, tmp.file("scenes/packings/p.txt"));
  const Particles p = initial_packing(s, "");
  EXPECT_EQ(p.size(), 2u);
  tmp.write("scenes/packings/p.txt", "1 1 0.5 1\n5 2 0.3 1\n");  // cuts the base by 0.2 d
  EXPECT_THROW(initial_packing(s, ""), DataError);
}

TEST(PackingScene, DiameterRangeChecked) {
  try {
    parse_scene("[packing]\ndiameter_min = 1.2\n", "s.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml:2: packing.diameter_min = 1.2: must be <= packing.diameter_max = 1.1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_scene("[packing]\nseed = -1\n", "s.toml"), ConfigError);
  EXPECT_THROW(parse_scene("[packing]\nseed = 1.5\n", "s.toml"), ConfigError);
  EXPECT_EQ(parse_scene("[packing]\nsource = \"/abs/p.txt\"\n", "s.toml").packing.source, "/abs/p.txt");
}

TEST(PackingCache, SceneGeneratesThroughTheCache) {
  test::TempDir tmp;
  Scene s;
  s.container = {12, 4, 20};
  s.material.fill_height = 8;
  s.packing.seed = 3;
  bool hit = false;
  const Particles p = initial_packing(s, tmp.path());
  EXPECT_TRUE(same(p, cached_packing(tiny(), tmp.path(), &hit)));
  EXPECT_TRUE(hit);
}

}  // namespace
}  // namespace granflow
