// Integrators: a free particle under gravity follows the exact parabola with each.
#include <gtest/gtest.h>

#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

// An integrator and, for velocity Verlet, its variant: "predicted" (the end-of-step
// state predicted), "staggered" (SPHinXsys's acoustic step), and either with "dual" time
// stepping (advection steps of several acoustic sub-steps, the last one shortened).
using IntegratorCase = std::pair<const char*, std::string>;
class Integrator : public ::testing::TestWithParam<IntegratorCase> {};

TEST_P(Integrator, FreeFallIsExactForConstantForce) {
  // Given one fluid particle with an initial velocity, gravity only, a fixed dt,
  nlohmann::json scene_json = nlohmann::json::parse(R"({
    "dimension": 2,
    "fluid": {"gravity": [0, -9.81]},
    "discretisation": {"spacing": 0.01},
    "domain": {"min": [-10, -10], "max": [10, 10]},
    "geometry": [{"type": "fluid_box", "min": [0, 0], "max": [0.01, 0.01],
                  "hydrostatic": false, "velocity": [1.5, 2.0]}],
    "kernel": {"type": "kernel.cubic_spline"},
    "eos": {"type": "eos.tait", "sound_speed": 10},
    "integrator": {"type": "integrator.symplectic", "fixed_time_step": 0.001},
    "run": {"end_time": 0.5},
    "output": {"frame_interval": 0}
  })");
  scene_json["integrator"]["type"] = GetParam().first;
  const std::string variant = GetParam().second;
  if (variant.find("predicted") != std::string::npos) scene_json["integrator"]["predict"] = true;
  if (variant.find("staggered") != std::string::npos)
    scene_json["integrator"]["scheme"] = "staggered";
  const bool dual = variant.find("dual") != std::string::npos;
  if (dual) scene_json["integrator"]["advection_cfl"] = 0.25;
  test::TempDir dir;
  test::write_text(dir.file("free.json"), scene_json.dump());
  const Scene scene = load_scene(dir.file("free.json"));
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(scene, catalog);
  // When it runs 500 steps,
  RunOptions o;
  o.write_output = false;
  o.progress = false;
  const auto summary = sim->run(o);
  // Then x(t) = x0 + u0 t + g t^2 / 2 and u = u0 + g t to round-off.
  const auto s = sim->snapshot();
  const double t = s.time;
  if (dual) {  // advection steps of at most 20 sub-steps, the last one may end past 0.5 s
    EXPECT_GE(summary.steps, 25);
    EXPECT_LT(summary.steps, 500);
    EXPECT_GE(t, 0.5 - 1e-12);
  } else {
    EXPECT_EQ(summary.steps, 500);
    EXPECT_NEAR(t, 0.5, 1e-12);
  }
  EXPECT_NEAR(s.position[0][0], 0.005 + 1.5 * t, 1e-12);
  EXPECT_NEAR(s.position[0][1], 0.005 + 2.0 * t - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(s.velocity[0][1], 2.0 - 9.81 * t, 1e-12);
  EXPECT_DOUBLE_EQ(s.density[0], 1000.0);
}

INSTANTIATE_TEST_SUITE_P(
    Integrators, Integrator,
    ::testing::Values(IntegratorCase{"integrator.symplectic", ""},
                      IntegratorCase{"integrator.velocity_verlet", ""},
                      IntegratorCase{"integrator.velocity_verlet", "predicted"},
                      IntegratorCase{"integrator.velocity_verlet", "staggered"},
                      IntegratorCase{"integrator.velocity_verlet", "predicted_dual"},
                      IntegratorCase{"integrator.velocity_verlet", "staggered_dual"}),
    [](const auto& info) {
      return std::string(info.param.first).substr(11) +
             (info.param.second.empty() ? "" : "_" + info.param.second);
    });

}  // namespace
}  // namespace flumen
