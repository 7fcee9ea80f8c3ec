// Generic harness: every pairwise force component conserves total linear momentum on a
// disordered, periodic particle set (docs/physics/diagnostics.md 9.4).
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "simulation_support.hpp"

namespace flumen {
namespace {

// The components that act on the fluid between particles: every registered viscosity,
// diffusion and correction component; fluid.continuity and fluid.momentum are always on.
std::vector<std::string> force_components() {
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  std::vector<std::string> names = {""};  // "": pressure force alone
  for (const auto& e : catalog.entries())
    if (e.info.kind == "viscosity" || e.info.kind == "diffusion" || e.info.kind == "correction")
      names.push_back(e.info.name);
  return names;
}

// A fully periodic box of fluid with the lattice jittered by 30 % of dp and a
// hydrostatic density that jumps at the vertical period, so that the flow is violent
// and disordered; with gravity g the total momentum must follow P(t) = P(0) + M g t.
// The 3D box is the smallest the periodic neighbour search allows (3 supports and slack).
nlohmann::json periodic_scene(int d, const std::string& component) {
  const double side = d == 2 ? 0.4 : 0.28, dp = d == 2 ? 0.01 : 0.02;  // 1600, 2744 particles
  nlohmann::json box = nlohmann::json::array(), zero = nlohmann::json::array(),
                 gravity = nlohmann::json::array();
  for (int k = 0; k < d; ++k) {
    box.push_back(side);
    zero.push_back(0.0);
    gravity.push_back(k == d - 1 ? -9.81 : 0.0);
  }
  nlohmann::json scene = {
      {"dimension", d},
      {"fluid", {{"density", 1000}, {"gravity", gravity}, {"expected_speed", 2.0}}},
      {"discretisation", {{"spacing", dp}, {"smoothing_ratio", 2.0}}},
      {"domain", {{"min", zero}, {"max", box}, {"periodic", d == 2 ? "xy" : "xyz"}}},
      {"geometry",
       {{{"type", "fluid_box"}, {"min", zero}, {"max", box}, {"jitter", 0.3}, {"seed", 7}}}},
      {"kernel", {{"type", "kernel.wendland_c2"}}},
      {"eos", {{"type", "eos.tait"}}},
      {"integrator", {{"type", "integrator.symplectic"}, {"cfl", 0.2}}},
      {"components", {{{"type", "fluid.continuity"}}, {{"type", "fluid.momentum"}}}},
      {"output", {{"frame_interval", 0}}},
      {"run", {{"end_time", 1.0}, {"max_steps", d == 2 ? 100 : 40}}}};
  if (!component.empty()) scene["components"].push_back({{"type", component}});
  // The kernel-gradient correction acts through the stages that ask for it.
  if (component == "correction.kernel_gradient")
    scene["components"][0]["gradient_correction"] = scene["components"][1]["gradient_correction"] =
        true;
  return scene;
}

class MomentumConservation : public ::testing::TestWithParam<int> {};

TEST_P(MomentumConservation, EveryForceComponentConservesMomentum) {
  const int d = GetParam();
  for (const auto& component : force_components()) {
    // Given the disordered periodic box with the component switched on,
    // When it runs 100 steps (40 in 3D, where a step costs 30 times more),
    const auto s = test::run_to_snapshot(periodic_scene(d, component));
    // Then P = M g t to round-off (the start is at rest), while the flow is not small.
    double P[3] = {0, 0, 0}, M = 0, scale = 0;
    for (std::size_t i = 0; i < s.id.size(); ++i) {
      M += s.mass[i];
      double speed2 = 0;
      for (int k = 0; k < d; ++k)
        P[k] += s.mass[i] * s.velocity[i][k], speed2 += s.velocity[i][k] * s.velocity[i][k];
      scale += s.mass[i] * std::sqrt(speed2);
    }
    P[d - 1] -= M * -9.81 * s.time;
    const double error = std::sqrt(P[0] * P[0] + P[1] * P[1] + P[2] * P[2]);
    std::printf("%dD, %s: |P - M g t| = %.3e of sum m|u| = %.3e (t = %.4f s)\n", d,
                component.empty() ? "pressure only" : component.c_str(), error, scale, s.time);
    EXPECT_GT(scale, 1e-3 * M * 9.81 * s.time) << "the flow must not be trivial";
    EXPECT_LE(error, 1e-10 * scale) << component;
  }
}

INSTANTIATE_TEST_SUITE_P(PeriodicBox, MomentumConservation, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

}  // namespace
}  // namespace flumen
