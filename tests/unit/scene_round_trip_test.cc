// scene_to_toml: every key written, loads back to the same Scene; and
// docs/scene.md documents every key with its true default; and the shipped
// scenes load.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "io/scene_file.hh"
#include "io/scene_keys.hh"
#include "scene_compare.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

/// A scene with every member away from its default.
Scene unusual_scene() {
  Scene s;
  s.name = "odd \"name\" \\ with\ttab, ünïcode";
  s.container = {37.5, 3.1, 41.0};
  s.grid = {1.1, 3};
  s.material = {33.3, 0.61, {{0.0, 0.63}, {12.5, 0.6}, {33.3, 0.555}}, 1234.5, 678.9, "nonlocal"};
  s.yield = {0.41, -1.5, 0.59, 0.1, 0.9, 0.45, true, 0.95, 0.28};
  s.nonlocal = {0.5, 1.2, 7.5, 0.31, 1e-8, 77};
  s.orifice = {18.75, 6.125, true, 1.7, false};
  s.push = {20.0, 30.0, -0.07, 15.5};
  s.walls = {0.35, 0.0};
  s.numerics = {0.3, 1.0e-3, false, 5, 0.1, 3.3e-7, 12345, 0.8, 0.45};
  s.packing = {"/data/packings/silo.dump", 42, 0.95, 1.05, 0.3, 2.5, false};
  s.discrete = {false, 0.07, 0.35, 7, 2.5, 0.7, 9, false, 0.02, 2e-3, true, 42, 0.25};
  s.physics = {0.98};
  return s;
}

TEST(SceneRoundTrip, DefaultScene) {
  test::expect_same_scene(parse_scene(scene_to_toml(Scene{}), "rt.toml"), Scene{});
}

TEST(SceneRoundTrip, EveryMemberChanged) {
  const Scene s = unusual_scene();
  const std::string text = scene_to_toml(s);
  test::expect_same_scene(parse_scene(text, "rt.toml"), s);
}

TEST(SceneRoundTrip, ThroughAFileAndOverrides) {
  test::TempDir tmp;
  const std::string path = tmp.write("rt.toml", scene_to_toml(unusual_scene()));
  Scene expected = unusual_scene();
  expected.grid.h = 1.5;
  const Scene s = load_scene(path, {"grid.h=1.5"});
  test::expect_same_scene(s, expected);
  // The effective text of the overridden scene loads back to it too.
  test::expect_same_scene(parse_scene(scene_to_toml(s), "rt2.toml"), expected);
}

TEST(SceneRoundTrip, ExactDoubles) {
  Scene s;
  s.grid.h = 0.1 + 0.2;  // not a short decimal
  s.numerics.relax_tolerance = 1e-300;
  s.container.width = 1e20;
  s.orifice.center = s.container.width / 2;
  test::expect_same_scene(parse_scene(scene_to_toml(s), "rt.toml"), s);
}

TEST(SceneRoundTrip, TextHasEveryKey) {
  const std::string text = scene_to_toml(Scene{});
  for (const SceneKey& k : scene_keys()) {
    EXPECT_NE(text.find(fmt::format("[{}]\n", k.section)), std::string::npos) << k.section;
    EXPECT_NE(text.find(fmt::format("\n{} = ", k.name)), std::string::npos) << k.full_name();
  }
}

/// The default of `k` as docs/scene.md writes it.
std::string default_text(const SceneKey& k) {
  Scene s;
  switch (k.kind) {
    case KeyKind::Real: return fmt::format("{}", *k.real(s));
    case KeyKind::Integer: return fmt::format("{}", *k.integer(s));
    case KeyKind::Boolean: return *k.boolean(s) ? "true" : "false";
    case KeyKind::String: return fmt::format("\"{}\"", *k.text(s));
    case KeyKind::Profile: return "[]";
  }
  return "";
}

TEST(SceneDocs, EveryKeyDocumentedWithItsDefault) {
  const std::string doc = test::read_text(GRANFLOW_SOURCE_DIR "/docs/scene.md");
  ASSERT_FALSE(doc.empty());
  for (const SceneKey& k : scene_keys()) {
    // A table row: | `section.key` | unit | default | ...
    const std::string row = fmt::format("| `{}` |", k.full_name());
    const size_t at = doc.find(row);
    ASSERT_NE(at, std::string::npos) << k.full_name() << " not in docs/scene.md";
    const std::string line = doc.substr(at, doc.find('\n', at) - at);
    EXPECT_NE(line.find(fmt::format("| `{}` |", default_text(k))), std::string::npos)
        << k.full_name() << ": default " << default_text(k) << " not in: " << line;
  }
}

TEST(ShippedScenes, AllLoad) {
  int n = 0;
  for (const char* dir : {GRANFLOW_SOURCE_DIR "/config", GRANFLOW_SOURCE_DIR "/config/tests"})
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".toml") {
        SCOPED_TRACE(e.path().string());
        EXPECT_NO_THROW(load_scene(e.path().string()));
        ++n;
      }
  EXPECT_GE(n, 4);
}

TEST(ShippedScenes, SeedScenesSayWhatTheIssueSays) {
  const Scene silo = load_scene(GRANFLOW_SOURCE_DIR "/config/silo_seed.toml");
  EXPECT_EQ(silo.container.width, 150);
  EXPECT_EQ(silo.container.depth, 8);
  EXPECT_EQ(silo.container.height, 70);
  EXPECT_EQ(silo.orifice.width, 8);
  EXPECT_EQ(silo.orifice.center, 75);
  EXPECT_TRUE(silo.orifice.open);
  const Scene push = load_scene(GRANFLOW_SOURCE_DIR "/config/push_seed.toml");
  EXPECT_FALSE(push.orifice.open);
  EXPECT_EQ(push.push.x_min, 75);
  EXPECT_EQ(push.push.x_max, 150);
  EXPECT_EQ(push.push.speed, 0.05);
}

}  // namespace
}  // namespace granflow
