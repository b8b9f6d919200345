#include "model/grid.hh"

#include <algorithm>
#include <cmath>

#include "model/verify.hh"

namespace granflow {

Grid Grid::for_container(double width, double depth, double height, double h, int y_layers) {
  VERIFY(width > 0 && depth > 0 && height > 0 && h > 0 && y_layers >= 1, "container and spacing must be positive");
  Grid g;
  g.nx = std::max(1, int(std::lround(width / h)));
  g.h = width / g.nx;
  g.nz = std::max(1, int(std::ceil(height / g.h - 1e-9)));
  g.ny = y_layers;
  g.hy = depth / g.ny;
  return g;
}

}  // namespace granflow
