// Still-water tank (issue 3): hydrostatic pressure, fluid at rest, no wall penetration.
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/simulation.hpp"
#include "simulation_support.hpp"

namespace flumen {
namespace {

struct StillWaterCase {
  const char* scene;
  const char* wall_method;
  double max_pressure_l2;           // relative L2 of p against rho g (H - z)
  double max_speed_fraction;        // of sqrt(g H)
  double min_wall_distance;         // in dp, from the inner wall faces
  bool surface_walls = false;       // one marker layer (repulsive Kos, ghost, semi-analytic)
  const char* form = nullptr;       // "form" of the wall component, if not the default
  bool shepard = false;             // the Shepard density filter instead of density diffusion
  bool corrected = false;           // continuity with the kernel-gradient correction
  bool shipped_integrator = false;  // the scene's symplectic scheme, not velocity Verlet
};

class StillWater2D : public ::testing::TestWithParam<StillWaterCase> {};

TEST_P(StillWater2D, HydrostaticAtRestAfterTwoSeconds) {
  const auto& c = GetParam();
  // Given the shipped tank (H = 0.5 m, dp = H/25) with the wall method under test,
  auto json = test::shipped_scene(c.scene);
  json["components"][4]["type"] = c.wall_method;
  if (c.form) json["components"][4]["form"] = c.form;
  if (c.shepard) json["components"][3] = {{"type", "correction.shepard_filter"}, {"interval", 30}};
  if (c.corrected) {
    json["components"].push_back({{"type", "correction.kernel_gradient"}});
    json["components"][0]["gradient_correction"] = true;
  }
  // The wall method itself keeps its particles out of the sums (repulsive, ghost,
  // semi-analytic walls) and out of the viscosity (ghost, semi-analytic).
  if (c.surface_walls) {
    json["geometry"][1]["layers"] = 1;  // wall particles only mark the tank
  }
  // When it runs for 2 s of physical time,
  // Run faster than the shipped scene: velocity Verlet at the scene's CFL 0.2 (one rate
  // evaluation a step, against two of the symplectic scheme) and, where the terms are the
  // plain ones, fluid.wcsph (the same rates to round-off). Measured (2026-12-16), pressure
  // L2 and max speed as with the shipped scheme to the printed digits for dummy, polyline,
  // ghost, semi-analytic and dynamic walls; repulsive 0.1216 / 0.259 against 0.1176 / 0.277,
  // Kos 0.2903 / 0.279 against 0.2917 / 0.282.
  if (!c.shipped_integrator) json["integrator"] = test::predicted_velocity_verlet(0.2);
  const auto s = test::run_to_snapshot(c.corrected ? json : test::fused_fluid_terms(json));
  // Then the pressure is hydrostatic, the fluid is at rest and no particle crossed a wall.
  const double H = 0.5, W = 1.0, g = 9.81, rho0 = 1000, dp = 0.02;
  double err2 = 0, ref2 = 0, umax = 0, dmin = INFINITY;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.kind[i] != 0) continue;
    const double x = s.position[i][0], z = s.position[i][1];
    const double pex = rho0 * g * (H - z);
    err2 += (s.pressure[i] - pex) * (s.pressure[i] - pex);
    ref2 += pex * pex;
    umax = std::max(umax, std::hypot(s.velocity[i][0], s.velocity[i][1]));
    dmin = std::min({dmin, x, W - x, z});
    ++n;
  }
  const double l2 = std::sqrt(err2 / ref2), speed = umax / std::sqrt(g * H);
  std::printf(
      "%s, %s: pressure L2 = %.4f, max speed = %.5f sqrt(gH), min wall distance = %.3f dp (%zu "
      "fluid)\n",
      c.scene, c.wall_method, l2, speed, dmin / dp, n);
  EXPECT_EQ(n, 1250u);
  EXPECT_LE(l2, c.max_pressure_l2);
  EXPECT_LT(speed, c.max_speed_fraction);
  EXPECT_GE(dmin, c.min_wall_distance * dp);
}

INSTANTIATE_TEST_SUITE_P(
    WallMethods, StillWater2D,
    ::testing::Values(
        StillWaterCase{"still_water2d.json", "boundary.dummy", 0.02, 0.01, 0.25},
        StillWaterCase{"still_water2d.json", "boundary.dynamic", 0.02, 0.01, 0.25},
        // The same tank from a fluid polygon and an open wall polyline.
        StillWaterCase{"still_water2d_polyline.json", "boundary.dummy", 0.02, 0.01, 0.25},
        // Monaghan & Kajtar (2009) repulsive walls are not settled after 2 s
        // (measured L2 11.8 %, max speed 0.28 sqrt(gH)); the bounds state that.
        StillWaterCase{"still_water2d.json", "boundary.repulsive", 0.15, 0.35, 0.25},
        // The Monaghan & Kos (1999) form, one wall layer: measured L2 28.8 %, max speed
        // 0.32 sqrt(gH), gap about 1 dp; the bounds state that.
        StillWaterCase{"still_water2d.json", "boundary.repulsive", 0.35, 0.40, 0.25, true,
                       "kos1999"},
        StillWaterCase{"still_water2d.json", "boundary.ghost", 0.02, 0.01, 0.25, true},
        StillWaterCase{"still_water2d.json", "boundary.semi_analytic", 0.02, 0.01, 0.25, true},
        // Dummy walls with the Shepard density filter every 30 steps in place of the
        // density diffusion: measured L2 2.68 % (without either 5.6 %, with the Fourtakas
        // diffusion 1.07 %); the bound states that.
        StillWaterCase{"still_water2d.json", "boundary.dummy", 0.03, 0.01, 0.25, false, nullptr,
                       true, false, true},
        // The same with velocity Verlet, whose one evaluation is at the step's end: the
        // filtered density must survive the step's second half kick (it did not before
        // 2026-12-16: L2 83.7 %). Measured L2 3.58 %, speed 0.0024 sqrt(gH).
        StillWaterCase{"still_water2d.json", "boundary.dummy", 0.04, 0.01, 0.25, false, nullptr,
                       true},
        // Dummy walls with the corrected kernel gradient in continuity
        // (correction.kernel_gradient): the same bounds as without it. Measured: L2 1.09 %,
        // speed 0.001 sqrt(gH). Corrected in momentum too, the surface is not at rest
        // after 2 s (L2 4.4 %, 0.16 sqrt(gH); momentum alone 1.08 %, 0.018): stated in
        // docs/validation.md, not asserted here.
        StillWaterCase{"still_water2d.json", "boundary.dummy", 0.02, 0.01, 0.25, false, nullptr,
                       false, true}),
    [](const auto& info) {
      std::string n = info.param.wall_method;
      std::string s = info.param.scene;
      return n.substr(n.find('.') + 1) +
             (s.find("polyline") != std::string::npos ? "_polyline" : "") +
             (info.param.form ? std::string("_") + info.param.form : std::string()) +
             (info.param.shepard ? "_shepard" : "") +
             (info.param.shepard && !info.param.shipped_integrator ? "_velocity_verlet" : "") +
             (info.param.corrected ? "_corrected_continuity" : "");
    });

}  // namespace
}  // namespace flumen
