#include "dds/field_frame_builder.hh"

#include <span>
#include <vector>

namespace granflow::dds {

namespace {

/// `to` = `from` converted to float32, as the session writer stores it.
void copy_f32(std::vector<float>& to, std::span<const double> from) {
  to.resize(from.size());
  for (size_t i = 0; i < from.size(); ++i) to[i] = static_cast<float>(from[i]);
}

}  // namespace

void fill_field_frame(granflow::FieldFrame& out, const std::string& unit, const Grid& grid, const FrameView& frame) {
  out.unit(unit);
  out.step(static_cast<uint64_t>(frame.step));
  out.sim_time(frame.time);
  out.nx(static_cast<uint32_t>(grid.nx));
  out.ny(static_cast<uint32_t>(grid.ny));
  out.nz(static_cast<uint32_t>(grid.nz));
  out.h(grid.h);
  out.hy(grid.hy);
  out.origin({0.0, 0.0, 0.0});  // the session file's /grid origin
  copy_f32(out.phi(), frame.phi);
  copy_f32(out.velocity(), frame.velocity);
  copy_f32(out.stress(), frame.stress);
  copy_f32(out.surface(), frame.surface);
  if (frame.solid.empty()) out.solid().assign(frame.phi.size(), 0.0f);  // no plate
  else copy_f32(out.solid(), frame.solid);
}

}  // namespace granflow::dds
