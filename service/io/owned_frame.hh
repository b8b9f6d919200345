// OwnedFrame: a copy of one FrameView (session_writer.hh) that owns its
// fields, to hand a frame to a writer on another thread (the model's buffers
// behind a FrameView change at the next step).
#pragma once

#include <cstdint>
#include <vector>

#include "io/session_writer.hh"

namespace granflow {

struct OwnedFrame {
  double time = 0;             ///< sim time, tau
  int64_t step = 0;            ///< continuum steps since t = 0
  int64_t discharged = 0;      ///< coupled runs: cumulative particles out
  int64_t particles_in = 0;    ///< coupled runs: particles in the container
  std::vector<double> phi, velocity, stress, surface, solid;  ///< as in FrameView

  /// Copies `v`'s fields.
  static OwnedFrame copy_of(const FrameView& v) {
    OwnedFrame f;
    f.time = v.time, f.step = v.step, f.discharged = v.discharged, f.particles_in = v.particles_in;
    f.phi.assign(v.phi.begin(), v.phi.end());
    f.velocity.assign(v.velocity.begin(), v.velocity.end());
    f.stress.assign(v.stress.begin(), v.stress.end());
    f.surface.assign(v.surface.begin(), v.surface.end());
    f.solid.assign(v.solid.begin(), v.solid.end());
    return f;
  }
  /// A view of this copy (valid while it lives).
  FrameView view() const {
    FrameView v;
    v.time = time, v.step = step, v.discharged = discharged, v.particles_in = particles_in;
    v.phi = phi, v.velocity = velocity, v.stress = stress, v.surface = surface, v.solid = solid;
    return v;
  }
};

}  // namespace granflow
