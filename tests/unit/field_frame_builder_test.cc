// FieldFrame assembly: the same values, order and sign as the session file
// (both come from RunModel::frame(); the session writer stores float32 too).
#include <gtest/gtest.h>

#include "run/run_model.hh"
#include "dds/field_frame_builder.hh"
#include "io/scene_file.hh"

TEST(FieldFrameBuilder, CarriesTheModelFieldsAsFloat32InSessionOrder) {
  const granflow::Scene scene = granflow::load_scene(std::string(GRANFLOW_SOURCE_DIR) + "/config/tests/column_small.toml");
  granflow::RunModel model(scene);
  model.relax_to_equilibrium();
  model.advance_to(0.5);
  std::vector<double> velocity;
  granflow::FieldFrame frame;
  granflow::dds::fill_field_frame(frame, "silo", model.continuum().grid(), model.frame(velocity));

  const granflow::ContinuumSolver& s = model.continuum();
  const granflow::Grid& g = s.grid();
  EXPECT_EQ(frame.unit(), "silo");
  EXPECT_EQ(frame.step(), static_cast<uint64_t>(s.steps()));
  EXPECT_EQ(frame.sim_time(), s.time());
  EXPECT_EQ(frame.nx(), static_cast<uint32_t>(g.nx));
  EXPECT_EQ(frame.ny(), static_cast<uint32_t>(g.ny));
  EXPECT_EQ(frame.nz(), static_cast<uint32_t>(g.nz));
  EXPECT_EQ(frame.h(), g.h);
  EXPECT_EQ(frame.hy(), g.hy);
  ASSERT_EQ(frame.phi().size(), g.cells());
  ASSERT_EQ(frame.stress().size(), 6 * g.cells());
  ASSERT_EQ(frame.velocity().size(), 3 * g.cells());
  ASSERT_EQ(frame.surface().size(), g.cells());
  ASSERT_EQ(frame.solid().size(), g.cells());
  const std::vector<double> v = s.cell_velocity();
  long empty = 0;
  for (size_t c = 0; c < g.cells(); ++c) {
    // A cell holding no material (fill 0) shows phi 0 and no velocity (RunModel::frame()).
    const bool material = s.fill()[c] > 0;
    empty += !material;
    ASSERT_EQ(frame.phi()[c], material ? static_cast<float>(s.phi()[c]) : 0.0f);
    ASSERT_EQ(frame.surface()[c], static_cast<float>(s.level_set()[c]));
    ASSERT_EQ(frame.solid()[c], 0.0f);  // no plate
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(frame.velocity()[3 * c + k], material ? static_cast<float>(v[3 * c + k]) : 0.0f);
    for (int k = 0; k < 6; ++k) ASSERT_EQ(frame.stress()[6 * c + k], static_cast<float>(s.stress()[6 * c + k]));
  }
  EXPECT_GT(empty, 0);  // the column's container is taller than its fill
  // Sign: a column at rest is in compression (tensile positive), zz < 0 at the bottom.
  EXPECT_LT(frame.stress()[6 * g.cell(g.nx / 2, 0, 0) + 2], 0.0f);
}
