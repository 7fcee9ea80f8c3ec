// fluid.wcsph gives the rates of fluid.continuity + fluid.momentum + viscosity.artificial
// + viscosity.laminar + diffusion.density with the same options, to round-off (issue 12).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "simulation_support.hpp"

namespace flumen {
namespace {

struct Options {
  std::string name, continuity, momentum, diffusion, wall, viscosity;
  double alpha, beta, delta;
  int dimension;
  bool staggered = false;  // the staggered scheme: one evaluation for each rate
  double nu = 0;           // laminar viscosity (m^2/s)
};

// A jittered water column of uniform density (not hydrostatic, so that the diffusion
// acts) against a closed tank: gravity, the jitter and the density jump at the walls make
// all four terms non-zero from the first step. Three steps of velocity Verlet at a fixed dt.
nlohmann::json scene(const Options& o, bool fused) {
  const int d = o.dimension;
  const double dp = d == 2 ? 0.02 : 0.04;
  nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array(),
                 tank = nlohmann::json::array(), dmin = nlohmann::json::array(),
                 dmax = nlohmann::json::array(), g = nlohmann::json::array();
  for (int k = 0; k < d; ++k) {
    lo.push_back(0.0);
    hi.push_back(k == 0 ? 0.3 : (k == d - 1 ? 0.3 : 0.2));
    tank.push_back(k == 0 ? 0.6 : (k == d - 1 ? 0.5 : 0.2));
    dmin.push_back(-0.2);
    dmax.push_back(0.8);
    g.push_back(k == d - 1 ? -9.81 : 0.0);
  }
  nlohmann::json wall = {{"type", o.wall}};
  if (!o.viscosity.empty()) wall["viscosity"] = o.viscosity;
  nlohmann::json components;
  if (fused) {
    components = {{{"type", "fluid.wcsph"},
                   {"continuity_form", o.continuity},
                   {"momentum_form", o.momentum},
                   {"alpha", o.alpha},
                   {"beta", o.beta},
                   {"delta", o.delta},
                   {"diffusion_form", o.diffusion},
                   {"nu", o.nu}},
                  wall};
  } else {
    components = {{{"type", "fluid.continuity"}, {"form", o.continuity}},
                  {{"type", "fluid.momentum"}, {"form", o.momentum}},
                  wall};
    if (o.alpha > 0 || o.beta > 0)
      components.push_back(
          {{"type", "viscosity.artificial"}, {"alpha", o.alpha}, {"beta", o.beta}});
    if (o.nu > 0) components.push_back({{"type", "viscosity.laminar"}, {"nu", o.nu}});
    if (o.delta > 0)
      components.push_back(
          {{"type", "diffusion.density"}, {"delta", o.delta}, {"form", o.diffusion}});
  }
  nlohmann::json integrator = {{"type", "integrator.velocity_verlet"}, {"fixed_time_step", 2e-4}};
  if (o.staggered) integrator["scheme"] = "staggered";
  return {{"dimension", d},
          {"fluid", {{"density", 1000}, {"gravity", g}}},
          {"discretisation", {{"spacing", dp}, {"smoothing_ratio", 1.3}}},
          {"domain", {{"min", dmin}, {"max", dmax}}},
          {"geometry",
           {{{"type", "fluid_box"},
             {"min", lo},
             {"max", hi},
             {"hydrostatic", false},
             {"jitter", 0.2},
             {"seed", 3}},
            {{"type", "wall_box"}, {"min", lo}, {"max", tank}, {"layers", 3}}}},
          {"kernel", {{"type", "kernel.wendland_c2"}}},
          {"eos", {{"type", "eos.tait"}, {"sound_speed", 20}}},
          {"integrator", integrator},
          {"components", components},
          {"output", {{"frame_interval", 0}}},
          {"run", {{"end_time", 1.0}, {"max_steps", 3}}}};
}

class FusedFluidPass : public ::testing::TestWithParam<Options> {};

// Three steps at dt = 2e-4 s. The two forms sum the same terms in another order, so they
// may differ by round-off, ~1e-16 of the sums, amplified over three steps (measured: at
// most 3e-16 of the velocity change, the density equal). The bound, 1e-10 of the change
// over the run, is that with a wide margin, and a wrong term fails it by far: a 1 % change
// of alpha or of delta in the fused form alone moves the velocity or the density by
// 4e-6 to 6e-3 of its change (checked by hand, 2026-12-16).
TEST_P(FusedFluidPass, GivesTheRatesOfTheSeparateComponents) {
  const auto& o = GetParam();
  const auto separate = test::run_to_snapshot(scene(o, false));
  const auto fused = test::run_to_snapshot(scene(o, true));
  const auto start = [&] {  // the state before the first step
    const test::SceneFile file(scene(o, false));
    PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
    return Simulation::create(load_scene(file.path), catalog)->snapshot();
  }();
  ASSERT_EQ(separate.id.size(), fused.id.size());
  double du = 0, drho = 0, dev_u = 0, dev_rho = 0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < fused.id.size(); ++i) {
    ASSERT_EQ(separate.id[i], fused.id[i]);
    ASSERT_EQ(start.id[i], fused.id[i]);
    if (fused.kind[i] != kFluid) continue;
    ++fluid;
    for (int k = 0; k < 3; ++k) {
      du = std::max(du, std::abs(separate.velocity[i][k] - start.velocity[i][k]));
      dev_u = std::max(dev_u, std::abs(fused.velocity[i][k] - separate.velocity[i][k]));
    }
    drho = std::max(drho, std::abs(separate.density[i] - start.density[i]));
    dev_rho = std::max(dev_rho, std::abs(fused.density[i] - separate.density[i]));
  }
  ASSERT_GT(fluid, 100u);
  ASSERT_GT(du, 0);
  ASSERT_GT(drho, 0);
  std::printf("%s: max |du| %.3e, fused - separate %.3e; max |drho| %.3e, fused - separate %.3e\n",
              o.name.c_str(), du, dev_u, drho, dev_rho);
  EXPECT_LE(dev_u, 1e-10 * du);
  EXPECT_LE(dev_rho, 1e-10 * drho);
}

INSTANTIATE_TEST_SUITE_P(
    Options, FusedFluidPass,
    ::testing::Values(Options{"dummy_no_slip_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0.02, 0, 0.1, 2},
                      Options{"dummy_free_slip_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "free_slip", 0.1, 0, 0.1, 2},
                      Options{"volume_product_molteni_beta_2d", "volume", "density_product",
                              "molteni_colagrossi", "boundary.dummy", "no_slip", 0.05, 0.5, 0.05,
                              2},
                      Options{"no_viscosity_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0, 0, 0.1, 2},
                      Options{"no_diffusion_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0.02, 0, 0, 2},
                      Options{"ghost_walls_2d", "mass", "density_squared", "fourtakas",
                              "boundary.ghost", "", 0.02, 0, 0.1, 2},
                      Options{"dummy_3d", "mass", "density_squared", "fourtakas", "boundary.dummy",
                              "no_slip", 0.02, 0, 0.1, 3},
                      // each rate alone, as the staggered scheme asks for them
                      Options{"staggered_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0.02, 0, 0.1, 2, true},
                      // the laminar term (nu = 1e-3 m^2/s, so that it is not lost in the
                      // others), with no-slip and free-slip wall particles, in 3D, alone
                      // and as the staggered scheme asks for it
                      Options{"laminar_no_slip_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0, 0, 0.1, 2, false, 1e-3},
                      Options{"laminar_free_slip_artificial_2d", "mass", "density_squared",
                              "fourtakas", "boundary.dummy", "free_slip", 0.02, 0, 0.1, 2, false,
                              1e-3},
                      Options{"laminar_only_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0, 0, 0, 2, false, 1e-3},
                      Options{"laminar_3d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0, 0, 0.1, 3, false, 1e-3},
                      Options{"laminar_staggered_2d", "mass", "density_squared", "fourtakas",
                              "boundary.dummy", "no_slip", 0, 0, 0.1, 2, true, 1e-3},
                      Options{"laminar_ghost_walls_2d", "mass", "density_squared", "fourtakas",
                              "boundary.ghost", "", 0, 0, 0.1, 2, false, 1e-3}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace flumen
