// drainage_widths: drains a silo scene with the coupled model and prints the
// discharge rate and the flowing zone's FWHM of -v_z at z = 0.5, 5.5, 10.5 d
// (time-averaged from 5 tau, as test_drainage_w40 measures them; the DEM
// reference silo's are 4.4, 8.5, 16.1 d), for any scene overrides, e.g.
//
//   build/tests/drainage_widths config/silo_w40.toml --set material.rheology=nonlocal --set grid.h=1.25
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../physics/drainage_profile.hh"
#include "io/packing_cache.hh"
#include "io/scene_file.hh"
#include "model/coupled_model.hh"

int main(int argc, char** argv) {
  using namespace granflow;
  CLI::App app{"Drain a silo scene (coupled model); print the discharge rate from 5 tau and the FWHM of -v_z"};
  std::string scene_path;
  std::vector<std::string> sets;
  double duration = 20.0;
  app.add_option("scene", scene_path, "scene file (TOML)")->required();
  app.add_option("--set", sets, "KEY=VALUE scene override (repeatable)");
  app.add_option("--duration", duration, "simulated time, tau (> 5)")->check(CLI::Range(5.5, 1e6));
  CLI11_PARSE(app, argc, argv);
  try {
    const Scene s = load_scene(scene_path, sets);
    CoupledModel model(s, initial_packing(s, ""));  // the scene's packing (file, or generated without a cache)
    model.relax_to_equilibrium();
    const std::vector<double> heights = {0.5, 5.5, 10.5};
    test::DownSpeedProfiles profiles(s.container.width, 0.1, heights);
    std::vector<double> times, counts;
    for (int n = 1; 0.1 * n <= duration + 1e-9; ++n) {
      const double t = 0.1 * n;
      model.advance_to(t);
      times.push_back(t);
      counts.push_back(double(model.discharged()));
      if (t >= 5.0 - 1e-9) profiles.add(model.continuum());
    }
    std::printf("discharge %.2f per tau (5-%g tau); FWHM of -v_z at z = 0.5, 5.5, 10.5: %.2f, %.2f, %.2f d; "
                "peaks %.3f %.3f %.3f\n",
                test::slope(times, counts, 5.0, duration), duration, profiles.width(0), profiles.width(1),
                profiles.width(2), profiles.peak(0), profiles.peak(1), profiles.peak(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drainage_widths: %s\n", e.what());
    return 78;
  }
  return 0;
}
