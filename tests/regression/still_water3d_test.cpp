// Still-water tank in 3D (issue 3): hydrostatic pressure, fluid at rest, no wall crossing.
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/simulation.hpp"
#include "simulation_support.hpp"

namespace flumen {
namespace {

struct StillWater3DCase {
  const char* wall_method;
  bool surface_walls;  // ghost / semi-analytic: one marker layer, walls outside the SPH sums
  // Repulsive walls: walls outside the SPH sums, and the fluid box inset by this much from
  // the walls (m); L2 and speed are then reported, not asserted.
  double repulsive_inset = -1;
  // Dual time stepping (advection CFL 0.25, the list kept over the acoustic sub-steps).
  bool dual = false;
};

class StillWater3D : public ::testing::TestWithParam<StillWater3DCase> {};

TEST_P(StillWater3D, HydrostaticAtRestAfterTwoSeconds) {
  const auto& c = GetParam();
  // Given the shipped column tank (0.4 m x 0.4 m, H = 1 m, dp = H/20, h = 2 dp),
  auto json = test::shipped_scene("still_water3d.json");
  json["components"][4]["type"] = c.wall_method;
  const bool repulsive = c.repulsive_inset >= 0;
  // Free slip with the wall particles (ghost and semi-analytic walls are so by themselves).
  if (repulsive) json["components"][4]["viscosity"] = "free_slip";
  if (c.surface_walls) json["geometry"][1]["layers"] = 1;
  if (repulsive) {
    const double d = c.repulsive_inset;
    json["geometry"][0]["min"] = {d, d, d};
    json["geometry"][0]["max"] = {0.4 - d, 0.4 - d, 1.0};
  }
  // When it runs for 2 s of physical time,
  // (faster than the shipped scene: the fluid terms in one pass, fluid.wcsph, the same
  // rates to round-off; and kick-drift-kick velocity Verlet at the scene's CFL 0.2, one
  // rate evaluation a step against the symplectic scheme's two; with dual time stepping
  // where the figures stay: measured 2026-12-16 without and with it, L2 and max speed,
  // dummy 0.0189 / 0.00096 and 0.0188 / 0.00103, dynamic 0.0174 / 0.00098 both, ghost
  // 0.0116 / 0.00049 and 0.0122 / 0.00051; it does not pay for semi-analytic walls, and
  // repulsive walls throw the surface out of the tank with it (L2 91 %))
  json["integrator"] = test::predicted_velocity_verlet(0.2);
  if (c.dual) json["integrator"]["advection_cfl"] = 0.25;
  const auto s = test::run_to_snapshot(test::fused_fluid_terms(json));
  // Then the pressure is hydrostatic (relative L2 against rho g (H - z) at most 2 %), the
  // largest speed is below 1 % of sqrt(g H) and no particle came closer than dp/4 to a wall.
  const double H = 1.0, W = 0.4, g = 9.81, rho0 = 1000, dp = 0.05;
  double err2 = 0, ref2 = 0, umax = 0, dmin = INFINITY;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.kind[i] != 0) continue;
    const auto& x = s.position[i];
    const double pex = rho0 * g * (H - x[2]);
    err2 += (s.pressure[i] - pex) * (s.pressure[i] - pex);
    ref2 += pex * pex;
    umax = std::max(
        umax, std::sqrt(s.velocity[i][0] * s.velocity[i][0] + s.velocity[i][1] * s.velocity[i][1] +
                        s.velocity[i][2] * s.velocity[i][2]));
    dmin = std::min({dmin, x[0], W - x[0], x[1], W - x[1], x[2]});
    ++n;
  }
  const double l2 = std::sqrt(err2 / ref2), speed = umax / std::sqrt(g * H);
  std::printf(
      "still_water3d, %s: pressure L2 = %.4f, max speed = %.5f sqrt(gH), min wall distance = "
      "%.3f dp (%zu fluid)\n",
      c.wall_method, l2, speed, dmin / dp, n);
  if (repulsive) {
    // Stable (no particle lost or through a wall) and kept at a distance; not at rest.
    EXPECT_EQ(n, 6u * 6u * 19u);
    EXPECT_GE(dmin, 1.0 * dp);
    return;
  }
  EXPECT_EQ(n, 1280u);
  EXPECT_LE(l2, 0.02);
  EXPECT_LT(speed, 0.01);
  EXPECT_GE(dmin, 0.25 * dp);
}

INSTANTIATE_TEST_SUITE_P(WallMethods, StillWater3D,
                         ::testing::Values(StillWater3DCase{"boundary.dummy", false, -1, true},
                                           StillWater3DCase{"boundary.dynamic", false, -1, true},
                                           StillWater3DCase{"boundary.ghost", true, -1, true},
                                           StillWater3DCase{"boundary.semi_analytic", true},
                                           // From the hydrostatic start at dp/2 from the
                                           // walls repulsive walls throw the surface out
                                           // of the tank within 0.08 s; 1.5 dp away they
                                           // stay (measured L2 29 %, speed 18 %).
                                           StillWater3DCase{"boundary.repulsive", false, 0.05}),
                         [](const auto& info) {
                           std::string n = info.param.wall_method;
                           return n.substr(n.find('.') + 1);
                         });

}  // namespace
}  // namespace flumen
