#include "model/discrete/particles.hh"

namespace granflow {

double Particles::volume() const {
  constexpr double kPi = 3.14159265358979323846;
  double v = 0;
  for (double d : diameter) v += kPi * d * d * d / 6.0;
  return v;
}

}  // namespace granflow
