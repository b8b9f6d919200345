// --set overrides: parsed as TOML values, applied before validation, checked the
// same way as file values, unknown keys rejected by name.
#include <gtest/gtest.h>

#include <string>

#include "io/scene_file.hh"
#include "io/scene_keys.hh"
#include "model/errors.hh"

namespace granflow {
namespace {

const char* kFile = "[grid]\nh = 2.5\n[orifice]\nopen = false\n";

std::string error_of(const std::vector<std::string>& sets, const std::string& text = kFile) {
  try {
    parse_scene(text, "x.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneOverrides, ReplaceFileValues) {
  const Scene s = parse_scene(kFile, "x.toml", {"grid.h=1.25", "orifice.open=true"});
  EXPECT_EQ(s.grid.h, 1.25);
  EXPECT_TRUE(s.orifice.open);
}

TEST(SceneOverrides, CreateMissingTablesAndKeys) {
  const Scene s = parse_scene(kFile, "x.toml", {"walls.mu=0.3", "numerics.reinit_every=7"});
  EXPECT_EQ(s.walls.mu, 0.3);
  EXPECT_EQ(s.numerics.reinit_every, 7);
}

TEST(SceneOverrides, IntegerForANumber) { EXPECT_EQ(parse_scene(kFile, "x.toml", {"grid.h=2"}).grid.h, 2.0); }

TEST(SceneOverrides, QuotedAndBareStrings) {
  EXPECT_EQ(parse_scene("", "x.toml", {"scene.name=\"silo two\""}).name, "silo two");
  EXPECT_EQ(parse_scene("", "x.toml", {"scene.name=silo2"}).name, "silo2");
  EXPECT_EQ(parse_scene("", "x.toml", {"scene.name=a b=c"}).name, "a b=c");  // split at the first '='
}

TEST(SceneOverrides, ArrayValue) {
  const Scene s = parse_scene("", "x.toml", {"material.phi_profile=[[0, 0.6], [20, 0.58]]"});
  const PhiProfile expected{{0.0, 0.6}, {20.0, 0.58}};
  EXPECT_EQ(s.material.phi_profile, expected);
}

TEST(SceneOverrides, LastOneWins) {
  EXPECT_EQ(parse_scene(kFile, "x.toml", {"grid.h=1", "grid.h=2"}).grid.h, 2.0);
}

TEST(SceneOverrides, ValidatedLikeFileValues) {
  EXPECT_EQ(error_of({"grid.h=-1"}), "--set grid.h=-1: grid.h = -1: must be > 0");
  const std::string e = error_of({"orifice.center=1"});
  EXPECT_NE(e.find("--set orifice.center=1: orifice.center = 1"), std::string::npos) << e;
  EXPECT_NE(e.find("orifice outside the base"), std::string::npos) << e;
}

TEST(SceneOverrides, FixAnInvalidFileValue) {
  EXPECT_EQ(error_of({"grid.h=1"}, "[grid]\nh = -1\n"), "");
}

TEST(SceneOverrides, WrongType) {
  const std::string e = error_of({"grid.h=abc"});
  EXPECT_NE(e.find("grid.h"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number, got string"), std::string::npos) << e;
  EXPECT_NE(error_of({"orifice.open=yes"}).find("expected a boolean"), std::string::npos);
}

TEST(SceneOverrides, NoKeyInjection) {
  // A value that would be a second TOML key/value pair is taken as a string.
  const std::string e = error_of({"grid.h=1\nfoo = 2"});
  EXPECT_NE(e.find("expected a number, got string"), std::string::npos) << e;
}

TEST(SceneOverrides, UnknownKeysAreNamed) {
  EXPECT_NE(error_of({"grid.hh=1"}).find("--set grid.hh=1: unknown key grid.hh"), std::string::npos);
  EXPECT_NE(error_of({"gird.h=1"}).find("unknown key gird.h"), std::string::npos);
}

TEST(SceneOverrides, Malformed) {
  for (const char* bad : {"grid.h", "gridh=1", ".h=1", "grid.=1", "=1"}) {
    const std::string e = error_of({bad});
    EXPECT_NE(e.find("expected section.key=value"), std::string::npos) << bad << ": " << e;
  }
}

TEST(SceneOverrides, SectionThatIsNotATable) {
  EXPECT_NE(error_of({"grid.h=1"}, "grid = 3\n").find("not a table"), std::string::npos);
}

}  // namespace
}  // namespace granflow
