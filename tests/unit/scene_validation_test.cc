// Scene loading: defaults, and every validation rule of scene_file.hh. Each bad
// scene must be a ConfigError naming the key, the file and the line.
#include <gtest/gtest.h>

#include <string>

#include "io/scene_file.hh"
#include "io/scene_keys.hh"
#include "model/errors.hh"
#include "scene_compare.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

/// The ConfigError message of parsing `text` as "x.toml", or "" if it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(text, "x.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneDefaults, EmptyFileGivesTheStructDefaults) {
  const Scene s = parse_scene("", "empty.toml");
  test::expect_same_scene(s, Scene{});
  EXPECT_EQ(s.source, "empty.toml");
}

TEST(SceneDefaults, EmptyTablesGiveTheStructDefaults) {
  test::expect_same_scene(parse_scene("[grid]\n[orifice]\n[numerics]\n", "x.toml"), Scene{});
}

TEST(SceneDefaults, KeysSetOnlyWhatTheySay) {
  const Scene s = parse_scene("[grid]\nh = 1.25\n[orifice]\nopen = true\n", "x.toml");
  EXPECT_EQ(s.grid.h, 1.25);
  EXPECT_TRUE(s.orifice.open);
  Scene expected;
  expected.grid.h = 1.25;
  expected.orifice.open = true;
  test::expect_same_scene(s, expected);
}

TEST(SceneDefaults, IntegerAcceptedForANumber) {
  EXPECT_EQ(parse_scene("[grid]\nh = 2\n", "x.toml").grid.h, 2.0);
}

TEST(SceneDefaults, ProfileIsRead) {
  const Scene s = parse_scene("[material]\nphi_profile = [[0, 0.62], [30.5, 0.58]]\n", "x.toml");
  const PhiProfile expected{{0.0, 0.62}, {30.5, 0.58}};
  EXPECT_EQ(s.material.phi_profile, expected);
}

TEST(SceneFile, LoadsFromDiskWithPathAsSource) {
  test::TempDir tmp;
  const std::string path = tmp.write("s.toml", "[scene]\nname = \"disk\"\n");
  const Scene s = load_scene(path);
  EXPECT_EQ(s.name, "disk");
  EXPECT_EQ(s.source, path);
}

TEST(SceneFile, MissingFileIsAConfigErrorNamingIt) {
  try {
    load_scene("/nonexistent/nope.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/nope.toml"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, ExactMessageFormat) {
  EXPECT_EQ(error_of("[scene]\nname = \"a\"\n\n[grid]\nh = -1\n"), "x.toml:5: grid.h = -1: must be > 0");
}

TEST(SceneFile, SyntaxErrorNamesFileAndLine) {
  const std::string e = error_of("[grid]\nh = 1\n[orifice\nopen = true\n");
  EXPECT_EQ(e.rfind("x.toml:3:", 0), 0u) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
}

TEST(SceneFile, DuplicateKeyIsAnError) {
  EXPECT_EQ(error_of("[grid]\nh = 1\nh = 2\n").rfind("x.toml:3:", 0), 0u) << error_of("[grid]\nh = 1\nh = 2\n");
}

TEST(SceneFile, AllProblemsAreReportedTogether) {
  const std::string e = error_of("[grid]\nh = -1\n[walls]\nmu = -2\nfoo = 1\n");
  EXPECT_NE(e.find("x.toml:2: grid.h"), std::string::npos) << e;
  EXPECT_NE(e.find("x.toml:4: walls.mu"), std::string::npos) << e;
  EXPECT_NE(e.find("x.toml:5: unknown key walls.foo"), std::string::npos) << e;
}

/// One bad scene: its text, and what the message must contain.
struct BadScene {
  const char* label;
  const char* text;
  const char* where;  ///< "x.toml:LINE" (or "x.toml" for a rule on defaults)
  const char* key;    ///< the key named
  const char* why;    ///< a fragment of the reason
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.label; }

class SceneRejects : public testing::TestWithParam<BadScene> {};

TEST_P(SceneRejects, WithKeyFileAndLine) {
  const BadScene& b = GetParam();
  const std::string e = error_of(b.text);
  ASSERT_FALSE(e.empty()) << "accepted: " << b.text;
  EXPECT_EQ(e.rfind(std::string(b.where) + ":", 0), 0u) << e;
  EXPECT_NE(e.find(b.key), std::string::npos) << e;
  EXPECT_NE(e.find(b.why), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(
    Structure, SceneRejects,
    testing::Values(BadScene{"unknown_table", "[gird]\nh = 1\n", "x.toml:1", "[gird]", "unknown table"},
                    BadScene{"unknown_key", "[grid]\n\nhh = 1\n", "x.toml:3", "grid.hh", "unknown key"},
                    BadScene{"top_level_key", "name = \"x\"\n", "x.toml:1", "scene.name", "unknown key name"},
                    BadScene{"section_not_table", "grid = 2\n", "x.toml:1", "grid", "must be a table"},
                    BadScene{"array_of_tables", "[[grid]]\nh = 1\n", "x.toml:1", "grid", "must be a table"},
                    BadScene{"subtable", "[grid.sub]\nh = 1\n", "x.toml:1", "grid.sub", "unknown key"}),
    [](const auto& info) { return std::string(info.param.label); });

INSTANTIATE_TEST_SUITE_P(
    Types, SceneRejects,
    testing::Values(
        BadScene{"string_for_number", "[grid]\nh = \"big\"\n", "x.toml:2", "grid.h", "expected a number, got string"},
        BadScene{"bool_for_number", "[container]\nwidth = true\n", "x.toml:2", "container.width", "expected a number"},
        BadScene{"int_for_bool", "[orifice]\nopen = 1\n", "x.toml:2", "orifice.open", "expected a boolean"},
        BadScene{"float_for_int", "[numerics]\nreinit_every = 2.5\n", "x.toml:2", "numerics.reinit_every",
                 "expected an integer"},
        BadScene{"number_for_string", "[scene]\nname = 3\n", "x.toml:2", "scene.name", "expected a string"},
        BadScene{"array_for_number", "[material]\nphi = [0.6]\n", "x.toml:2", "material.phi", "expected a number"},
        BadScene{"number_for_profile", "[material]\nphi_profile = 0.6\n", "x.toml:2", "material.phi_profile",
                 "expected an array"},
        BadScene{"profile_not_pairs", "[material]\nphi_profile = [[0, 0.6, 1]]\n", "x.toml:2",
                 "material.phi_profile", "pair"},
        BadScene{"profile_strings", "[material]\nphi_profile = [[0, \"a\"]]\n", "x.toml:2", "material.phi_profile",
                 "pair"},
        BadScene{"nan", "[grid]\nh = nan\n", "x.toml:2", "grid.h", "finite"},
        BadScene{"inf", "[container]\nwidth = inf\n", "x.toml:2", "container.width", "finite"},
        BadScene{"int_overflow", "[numerics]\nrelax_max_steps = 99999999999\n", "x.toml:2",
                 "numerics.relax_max_steps", "too large"},
        BadScene{"empty_name", "[scene]\nname = \"\"\n", "x.toml:2", "scene.name", "empty"}),
    [](const auto& info) { return std::string(info.param.label); });

INSTANTIATE_TEST_SUITE_P(
    Ranges, SceneRejects,
    testing::Values(
        BadScene{"width_zero", "[container]\nwidth = 0\n", "x.toml:2", "container.width", "> 0"},
        BadScene{"depth_negative", "[container]\ndepth = -1\n", "x.toml:2", "container.depth", "> 0"},
        BadScene{"height_zero", "[container]\nheight = 0\n", "x.toml:2", "container.height", "> 0"},
        BadScene{"h_zero", "[grid]\nh = 0\n", "x.toml:2", "grid.h", "> 0"},
        BadScene{"h_negative", "[grid]\nh = -2.5\n", "x.toml:2", "grid.h", "> 0"},
        BadScene{"h_above_width",
                 "[container]\nwidth = 10\nheight = 25\n[orifice]\ncenter = 5\n[material]\nfill_height = 20\n"
                 "[grid]\nh = 11\n",
                 "x.toml:9", "grid.h", "min(container.width, container.height) = 10"},
        BadScene{"h_above_height", "[container]\nheight = 3\n[push]\nz_max = 1\n[material]\nfill_height = 2\n"
                 "[grid]\nh = 4\n",
                 "x.toml:8", "grid.h", "min(container.width, container.height) = 3"},
        BadScene{"y_layers_negative", "[grid]\ny_layers = -1\n", "x.toml:2", "grid.y_layers", ">= 0"},
        BadScene{"fill_zero", "[material]\nfill_height = 0\n", "x.toml:2", "material.fill_height", "> 0"},
        BadScene{"fill_above_height", "[material]\nfill_height = 70.5\n", "x.toml:2", "material.fill_height",
                 "container.height = 70"},
        BadScene{"phi_zero", "[material]\nphi = 0\n", "x.toml:2", "material.phi", "in (0, 0.74]"},
        BadScene{"phi_high", "[material]\nphi = 0.75\n", "x.toml:2", "material.phi", "in (0, 0.74]"},
        BadScene{"profile_phi_high", "[material]\nphi_profile = [[0, 0.6], [10, 0.8]]\n", "x.toml:2",
                 "material.phi_profile", "entry 1: phi must be in (0, 0.74]"},
        BadScene{"profile_phi_zero", "[material]\nphi_profile = [[0, 0]]\n", "x.toml:2", "material.phi_profile",
                 "phi must be in (0, 0.74]"},
        BadScene{"profile_z_negative", "[material]\nphi_profile = [[-1, 0.6]]\n", "x.toml:2",
                 "material.phi_profile", "z must be"},
        BadScene{"profile_z_unsorted", "[material]\nphi_profile = [[10, 0.6], [5, 0.6]]\n", "x.toml:2",
                 "material.phi_profile", "increase"},
        BadScene{"bulk_zero", "[material]\nbulk_modulus = 0\n", "x.toml:2", "material.bulk_modulus", "> 0"},
        BadScene{"shear_negative", "[material]\nshear_modulus = -5\n", "x.toml:2", "material.shear_modulus", "> 0"},
        BadScene{"mu_0_negative", "[yield]\nmu_0 = -0.1\n", "x.toml:2", "yield.mu_0", ">= 0"},
        BadScene{"mu_min_negative", "[yield]\nmu_min = -0.1\n", "x.toml:2", "yield.mu_min", ">= 0"},
        BadScene{"mu_max_negative", "[yield]\nmu_max = -1\n", "x.toml:2", "yield.mu_max", ">= 0"},
        BadScene{"mu_2_negative", "[yield]\nmu_2 = -1\n", "x.toml:2", "yield.mu_2", ">= 0"},
        BadScene{"mu_min_above_max", "[yield]\nmu_min = 0.8\nmu_max = 0.6\n", "x.toml:2", "yield.mu_min",
                 "yield.mu_max = 0.6"},
        BadScene{"phi_0_high", "[yield]\nphi_0 = 0.9\n", "x.toml:2", "yield.phi_0", "in (0, 0.74]"},
        BadScene{"phi_sep_high", "[yield]\nphi_sep = 0.8\n", "x.toml:2", "yield.phi_sep", "in [0, 0.74]"},
        BadScene{"phi_sep_negative", "[yield]\nphi_sep = -0.1\n", "x.toml:2", "yield.phi_sep", "in [0, 0.74]"},
        BadScene{"i0_zero", "[yield]\ninertial_i0 = 0\n", "x.toml:2", "yield.inertial_i0", "> 0"},
        BadScene{"rheology_unknown", "[material]\nrheology = \"mu(I)\"\n", "x.toml:2", "material.rheology",
                 "must be \"local\" or \"nonlocal\""},
        BadScene{"rheology_not_string", "[material]\nrheology = 1\n", "x.toml:2", "material.rheology",
                 "expected a string"},
        BadScene{"nonlocal_a_zero", "[nonlocal]\na = 0\n", "x.toml:2", "nonlocal.a", "> 0"},
        BadScene{"nonlocal_b_negative", "[nonlocal]\nb = -1\n", "x.toml:2", "nonlocal.b", "> 0"},
        BadScene{"nonlocal_xi_max_zero", "[nonlocal]\nxi_max = 0\n", "x.toml:2", "nonlocal.xi_max", "> 0"},
        BadScene{"nonlocal_delta_mu_negative", "[nonlocal]\ndelta_mu = -0.1\n", "x.toml:2", "nonlocal.delta_mu", ">= 0"},
        BadScene{"nonlocal_tolerance_high", "[nonlocal]\ntolerance = 0.5\n", "x.toml:2", "nonlocal.tolerance",
                 "in (0, 0.1]"},
        BadScene{"nonlocal_iterations_zero", "[nonlocal]\nmax_iterations = 0\n", "x.toml:2",
                 "nonlocal.max_iterations", ">= 1"},
        BadScene{"dilatancy_k_negative", "[dilatancy]\nk = -1\n", "x.toml:2", "dilatancy.k", ">= 0"},
        BadScene{"dilatancy_phi_c_high", "[dilatancy]\nphi_c = 0.8\n", "x.toml:2", "dilatancy.phi_c",
                 "in (0, 0.74]"},
        BadScene{"dilatancy_a_phi_negative", "[dilatancy]\na_phi = -0.1\n", "x.toml:2", "dilatancy.a_phi",
                 ">= 0"},
        BadScene{"dilatancy_enabled_not_bool", "[dilatancy]\nenabled = 1\n", "x.toml:2", "dilatancy.enabled",
                 "expected a boolean"},
        BadScene{"orifice_width_zero", "[orifice]\nwidth = 0\n", "x.toml:2", "orifice.width", "> 0"},
        BadScene{"orifice_left", "[orifice]\ncenter = 2\nwidth = 8\n", "x.toml:2", "orifice.center",
                 "orifice outside the base"},
        BadScene{"orifice_right", "[orifice]\ncenter = 148\n", "x.toml:2", "orifice.center",
                 "orifice outside the base"},
        BadScene{"orifice_too_wide", "[orifice]\nwidth = 151\n", "x.toml:2", "orifice.width",
                 "orifice outside the base"},
        BadScene{"orifice_default_outside", "[container]\nwidth = 50\n", "x.toml", "orifice.center = 75 (default)",
                 "orifice outside the base"},
        BadScene{"push_x_min_negative", "[push]\nx_min = -1\n", "x.toml:2", "push.x_min", ">= 0"},
        BadScene{"push_x_min_above_max", "[push]\nx_min = 80\nx_max = 70\n", "x.toml:2", "push.x_min",
                 "push.x_max = 70"},
        BadScene{"push_x_max_above_width", "[push]\nx_max = 151\n", "x.toml:2", "push.x_max",
                 "container.width = 150"},
        BadScene{"push_z_max_negative", "[push]\nz_max = -1\n", "x.toml:2", "push.z_max", ">= 0"},
        BadScene{"push_z_max_at_height", "[push]\nz_max = 70\n", "x.toml:2", "push.z_max", "< container.height"},
        BadScene{"walls_mu_negative", "[walls]\nmu = -0.5\n", "x.toml:2", "walls.mu", ">= 0"},
        BadScene{"base_mu_negative", "[walls]\nbase_mu = -0.5\n", "x.toml:2", "walls.base_mu", ">= 0"},
        BadScene{"cfl_zero", "[numerics]\ncfl = 0\n", "x.toml:2", "numerics.cfl", "in (0, 1]"},
        BadScene{"cfl_high", "[numerics]\ncfl = 1.5\n", "x.toml:2", "numerics.cfl", "in (0, 1]"},
        BadScene{"dt_negative", "[numerics]\ndt = -0.01\n", "x.toml:2", "numerics.dt", ">= 0"},
        BadScene{"reinit_zero", "[numerics]\nreinit_every = 0\n", "x.toml:2", "numerics.reinit_every", ">= 1"},
        BadScene{"hourglass_high", "[numerics]\nhourglass = 0.6\n", "x.toml:2", "numerics.hourglass",
                 "in [0, 0.5]"},
        BadScene{"hourglass_negative", "[numerics]\nhourglass = -0.1\n", "x.toml:2", "numerics.hourglass",
                 "in [0, 0.5]"},
        BadScene{"relax_tol_zero", "[numerics]\nrelax_tolerance = 0\n", "x.toml:2", "numerics.relax_tolerance",
                 "> 0"},
        BadScene{"relax_steps_zero", "[numerics]\nrelax_max_steps = 0\n", "x.toml:2", "numerics.relax_max_steps",
                 ">= 1"},
        BadScene{"max_speed_zero", "[numerics]\nmax_speed_factor = 0\n", "x.toml:2", "numerics.max_speed_factor",
                 "> 0"},
        BadScene{"gravity_negative", "[physics]\ngravity = -1\n", "x.toml:2", "physics.gravity", ">= 0"}),
    [](const auto& info) { return std::string(info.param.label); });

/// Values at the edges of their ranges load.
TEST(SceneAccepts, RangeEdges) {
  const Scene s = parse_scene(
      "[material]\nphi = 0.74\nfill_height = 70\n"
      "[yield]\nphi_sep = 0\nmu_min = 0.3\nmu_max = 0.3\nmu_0 = 0\n"
      "[orifice]\ncenter = 4\nwidth = 8\n"
      "[push]\nx_min = 0\nx_max = 150\nz_max = 0\n"
      "[numerics]\ncfl = 1\ndt = 0\nhourglass = 0.5\nreinit_every = 1\nrelax_max_steps = 1\n"
      "[grid]\nh = 70\ny_layers = 0\n"
      "[physics]\ngravity = 0\n",
      "x.toml");
  EXPECT_EQ(s.material.phi, 0.74);
  EXPECT_EQ(s.orifice.center, 4.0);
  EXPECT_EQ(s.grid.h, 70.0);
  EXPECT_EQ(s.physics.gravity, 0.0);
}

TEST(SceneAccepts, OrificeFlushWithTheRightWall) {
  EXPECT_EQ(error_of("[orifice]\ncenter = 146\nwidth = 8\n"), "");
  EXPECT_NE(error_of("[orifice]\ncenter = 146.01\nwidth = 8\n"), "");
}

}  // namespace
}  // namespace granflow
