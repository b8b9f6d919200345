#include "io/live_sidecar.hh"

#include <stdexcept>

namespace granflow {

SidecarLayout session_sidecar_layout(const Grid& grid, const ParticleRecording* particles) {
  SidecarLayout layout;  // SessionWriter writes origin 0 and /frames/solid (SidecarLayout's defaults)
  layout.nx = grid.nx, layout.ny = grid.ny, layout.nz = grid.nz, layout.h = grid.h, layout.hy = grid.hy;
  layout.particle_rows = particles ? particles->max_particles : 0;
  return layout;
}

LiveSidecar::LiveSidecar(const std::string& session_path, const SidecarLayout& layout) {
  try {
    builder_ = std::make_unique<XdmfSidecarBuilder>(session_path, layout);
  } catch (...) {
    failure_ = std::current_exception();
  }
}

void LiveSidecar::drop() {
  failure_ = std::current_exception();
  builder_.reset();  // its temporaries go; the session goes on
}

void LiveSidecar::add_frame(const FrameView& frame) {
  if (!builder_) return;
  try {
    // The values the session holds (float32), so the derived speed and
    // pressure are those a sidecar made from the file would compute.
    velocity_.assign(frame.velocity.begin(), frame.velocity.end());
    stress_.assign(frame.stress.begin(), frame.stress.end());
    builder_->add_frame(frame.time, velocity_, stress_);
  } catch (...) {
    drop();
  }
}

void LiveSidecar::add_snapshot(double time, const Particles& particles) {
  if (!builder_) return;
  try {
    builder_->add_snapshot(time, int64_t(particles.size()));
  } catch (...) {
    drop();
  }
}

XdmfSidecar LiveSidecar::finish() {
  if (finished_) throw std::logic_error("LiveSidecar::finish() twice");
  finished_ = true;
  if (failure_) std::rethrow_exception(failure_);
  const std::unique_ptr<XdmfSidecarBuilder> builder = std::move(builder_);
  return builder->finish();
}

}  // namespace granflow
