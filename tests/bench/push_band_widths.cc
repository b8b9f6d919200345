// push_band_widths: the shear band over the edge of a pushed plate (issue 12,
// the push_seed target "the band widens with height"). Runs a pushed-base
// scene with the coupled model and prints, at z = 5, 10, 20 d (or --heights),
// the band's width: the FWHM of |dv_z/dx| of the vertical velocity v_z(x),
// time-averaged from --from tau (default 5) to the end every 0.1 tau and
// sampled every 0.1 d by bilinear interpolation of the node velocities (the
// profiles test_drainage_w40 takes, tests/physics/drainage_profile.hh), within
// half the distance from the plate's edge to the nearer side wall (so the
// walls' own gradients are not taken for the band). Also the peak gradient
// and v_z at the two ends of that window (the still side and the plug riding
// on the plate, whose speed is the plate's).
//
//   build/tests/push_band_widths config/push_seed.toml --duration 20
//   build/tests/push_band_widths config/push_seed.toml --set material.rheology=local
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../physics/drainage_profile.hh"
#include "io/scene_file.hh"
#include "run/run_model.hh"

int main(int argc, char** argv) {
  using namespace granflow;
  CLI::App app{"Run a pushed-base scene (coupled model); print the shear band's FWHM of |dv_z/dx| at given heights"};
  std::string scene_path;
  std::vector<std::string> sets;
  std::vector<double> heights = {5.0, 10.0, 20.0};
  double duration = 20.0, from = 5.0;
  app.add_option("scene", scene_path, "scene file (TOML) with a [push] plate")->required();
  app.add_option("--set", sets, "KEY=VALUE scene override (repeatable)");
  app.add_option("--duration", duration, "simulated time, tau")->capture_default_str();
  app.add_option("--from", from, "start of the time average, tau")->capture_default_str();
  app.add_option("--heights", heights, "heights above the base, d")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const Scene s = load_scene(scene_path, sets);
    if (!(s.push.x_max > s.push.x_min)) throw std::runtime_error(scene_path + ": the scene has no [push] plate");
    if (!(duration > from)) throw std::runtime_error("--duration must be past --from");
    // The band forms over the plate edge that is not at a wall.
    const double edge = s.push.x_min > 0 ? s.push.x_min : s.push.x_max;
    const double reach = 0.5 * std::min(edge, s.container.width - edge);
    const double dx = 0.1;
    const auto model = make_run_model(s);
    model->relax_to_equilibrium();
    test::DownSpeedProfiles profiles(s.container.width, dx, heights);
    int samples = 0;
    for (int n = 1; 0.1 * n <= duration + 1e-9; ++n) {
      model->advance_to(0.1 * n);
      if (0.1 * n >= from - 1e-9) profiles.add(model->continuum()), ++samples;
    }
    const size_t q0 = size_t(std::max(0.0, edge - reach) / dx), q1 = size_t((edge + reach) / dx);
    std::printf("%s: plate x = %g..%g d at %g d/tau (height %.3g d at the end); band at x = %g d, window +-%g d; "
                "v_z averaged over %d samples, %g-%g tau\n",
                s.name.c_str(), s.push.x_min, s.push.x_max, s.push.speed, model->continuum().plate_height(), edge,
                reach, samples, from, duration);
    std::printf("%8s %10s %14s %12s %12s\n", "z (d)", "FWHM (d)", "peak |dvz/dx|", "vz left", "vz right");
    for (size_t h = 0; h < heights.size(); ++h) {
      const std::vector<double> down = profiles.mean(h);
      const std::vector<double> window(down.begin() + q0, down.begin() + std::min(q1 + 1, down.size()));
      const std::vector<double> gradient = test::abs_gradient(window, dx);
      std::printf("%8.1f %10.2f %14.4g %12.4g %12.4g\n", heights[h], test::fwhm(gradient, dx),
                  *std::max_element(gradient.begin(), gradient.end()), -window.front(), -window.back());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "push_band_widths: %s\n", e.what());
    return 78;
  }
  return 0;
}
