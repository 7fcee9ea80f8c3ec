// discretisation.kernel_values "computed" (the neighbour list keeps only its pairs and
// each stage computes W and F from the renewal's positions) gives the results of
// "stored": bitwise where no pair joins a periodic image (the same r from the same
// positions, the same kernel), to round-off across a period (the Verlet refresh forms
// x_i - x_j + shift, the build and the stage (x_i + shift) - x_j).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "simulation_support.hpp"

namespace flumen {
namespace {

// The final state, and the neighbour list's bytes per pair.
std::pair<ParticleSnapshot, double> run(nlohmann::json scene, const char* kernel_values) {
  scene["discretisation"]["kernel_values"] = kernel_values;
  const test::SceneFile file(scene);
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(file.path), catalog);
  RunOptions o;
  o.write_output = false;
  o.progress = false;
  const RunSummary s = sim->run(o);
  return {sim->snapshot(), s.neighbour_list_bytes_per_particle / s.neighbours_per_particle};
}

// Runs both; the list that computes its kernel values holds no W and F (16 bytes a pair).
void expect_same_results(const nlohmann::json& scene, bool bitwise, const std::string& what);

// Largest difference of positions and velocities, relative to the largest |u| (or 1).
void expect_same(const ParticleSnapshot& a, const ParticleSnapshot& b, bool bitwise,
                 const std::string& what) {
  ASSERT_EQ(a.id, b.id) << what;
  double dx = 0, du = 0, umax = 0, scale = 0;
  for (std::size_t i = 0; i < a.id.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      dx = std::max(dx, std::abs(a.position[i][k] - b.position[i][k]));
      du = std::max(du, std::abs(a.velocity[i][k] - b.velocity[i][k]));
      umax = std::max(umax, std::abs(a.velocity[i][k]));
      scale = std::max(scale, std::abs(a.position[i][k]));
    }
  double drho = 0;
  for (std::size_t i = 0; i < a.id.size(); ++i)
    drho = std::max(drho, std::abs(a.density[i] - b.density[i]) / a.density[i]);
  if (bitwise) {
    EXPECT_EQ(dx, 0) << what;
    EXPECT_EQ(du, 0) << what;
    EXPECT_EQ(drho, 0) << what;
    EXPECT_EQ(a.pressure, b.pressure) << what;
  } else {
    // A few steps from a difference of one rounding in r: the state agrees to a few
    // hundred roundings of the positions' and velocities' scale.
    EXPECT_LE(dx, 1e-13 * scale) << what;
    EXPECT_LE(du, 1e-12 * std::max(umax, 1e-3)) << what;
    EXPECT_LE(drho, 1e-13) << what;
  }
}

void expect_same_results(const nlohmann::json& scene, bool bitwise, const std::string& what) {
  const auto [stored, stored_bytes] = run(scene, "stored");
  const auto [computed, computed_bytes] = run(scene, "computed");
  expect_same(stored, computed, bitwise, what);
  EXPECT_GE(stored_bytes - computed_bytes, 16) << what;
}

// Every shipped scene, 20 steps: the wall methods and components they use (dummy and
// dynamic walls, moving objects, laminar and artificial viscosity, density diffusion, the
// fused pass, probes) under both integrators and dual time stepping.
TEST(KernelValues, ComputedGiveTheStoredResultsOnEveryShippedScene) {
  for (const auto& file : test::shipped_scene_files()) {
    auto scene = test::read_json(file.path().string());
    scene["output"]["frame_interval"] = 0;
    scene["run"]["max_steps"] = 20;
    const bool periodic = scene["domain"].contains("periodic");
    expect_same_results(scene, !periodic, file.path().filename().string());
  }
}

// The dam break with each wall method and the corrections that read W or F in the
// state and post-step phases (after the particles have moved within the step), and the
// kernel-gradient correction of the rates.
TEST(KernelValues, ComputedGiveTheStoredResultsWithEveryWallAndCorrection) {
  for (const char* wall : {"boundary.dynamic", "boundary.dummy", "boundary.ghost",
                           "boundary.semi_analytic", "boundary.repulsive"}) {
    auto scene = test::shipped_scene("dambreak2d.json");
    scene["run"]["max_steps"] = 40;
    scene["kernel"] = {{"type", "kernel.wendland_c2"}};  // semi-analytic walls need it
    auto& components = scene["components"];
    for (auto& c : components)
      if (c["type"].get<std::string>().rfind("boundary.", 0) == 0) c = {{"type", wall}};
    components.push_back({{"type", "correction.shepard_filter"}, {"interval", 10}});
    components.push_back({{"type", "correction.xsph"}});
    components.push_back({{"type", "correction.shifting"}});
    components.push_back({{"type", "correction.artificial_stress"}});
    if (std::string(wall) != "boundary.semi_analytic")
      components.push_back({{"type", "correction.kernel_gradient"}});
    expect_same_results(scene, true, wall);
  }
}

}  // namespace
}  // namespace flumen
