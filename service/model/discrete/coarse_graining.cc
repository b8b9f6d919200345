#include "model/discrete/coarse_graining.hh"

#include <cmath>

namespace granflow {

int coarse_graining_passes(double length, double h) { return int(std::lround(2.0 * length * length / (h * h))); }

void coarse_grain_along_x(const Grid& g, int passes, std::vector<double>& solid) {
  if (passes <= 0 || g.nx < 2) return;
  std::vector<double> row(size_t(g.nx));
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      double* f = &solid[g.cell(0, j, k)];
      for (int pass = 0; pass < passes; ++pass) {
        row.assign(f, f + g.nx);
        const int last = g.nx - 1;
        f[0] = 0.75 * row[0] + 0.25 * row[1];  // the wall reflects: the missing neighbour is the cell itself
        for (int i = 1; i < last; ++i) f[i] = 0.25 * row[i - 1] + 0.5 * row[i] + 0.25 * row[i + 1];
        f[last] = 0.25 * row[last - 1] + 0.75 * row[last];
      }
    }
}

}  // namespace granflow
