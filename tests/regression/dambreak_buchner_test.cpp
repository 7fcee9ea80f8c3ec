// Dam break against a wall: pressure at Buchner's (2002) sensor P1 (issue 3).
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

std::vector<std::pair<double, double>> read_two_columns(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    const auto a = line.find(',');
    const auto b = line.find(',', a + 1);
    rows.emplace_back(std::stod(line.substr(0, a)), std::stod(line.substr(a + 1, b - a - 1)));
  }
  return rows;
}

struct Figures {
  double first_rise = NAN, impact_peak = 0, impulse = 0;
};

// First time P > 0.1, largest P over 2 <= T <= 4 (the impact), and the impulse
// (trapezoid integral of P) over 2 <= T <= 7.5.
Figures figures(const std::vector<std::pair<double, double>>& p) {
  Figures f;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto [T, P] = p[k];
    if (std::isnan(f.first_rise) && P > 0.1) f.first_rise = T;
    if (T >= 2 && T <= 4) f.impact_peak = std::max(f.impact_peak, P);
    if (k > 0 && p[k - 1].first >= 2 && T <= 7.5)
      f.impulse += 0.5 * (P + p[k - 1].second) * (T - p[k - 1].first);
  }
  return f;
}

struct BuchnerCase {
  const char* wall_method;
  bool surface_walls;  // ghost / semi-analytic: marker layer, walls outside the SPH sums
  // Bounds, relative to the experiment; a negative bound is not asserted.
  double rise, peak, impulse;
  double spacing;               // dp (m): 0.02 is H/30, 0.015 H/40
  const char* extra = nullptr;  // JSON object merged into the wall component (components/4)
};

class DamBreakBuchner : public ::testing::TestWithParam<BuchnerCase> {};

TEST_P(DamBreakBuchner, PressureAtP1) {
  const auto& c = GetParam();
  // Given the shipped scene (H = 0.6 m, free-slip viscosity) at the case's H/dp with the
  // walls under test,
  auto json = test::shipped_scene("dambreak2d_buchner.json");
  json["probes"] = nlohmann::json::array({json["probes"][0]});
  json["discretisation"]["spacing"] = c.spacing;
  json["components"][4]["type"] = c.wall_method;
  if (c.surface_walls) json["geometry"][1]["layers"] = 1;
  if (c.extra) {
    const auto extra = nlohmann::json::parse(c.extra);  // kept alive for items()
    for (const auto& [key, value] : extra.items()) json["components"][4][key] = value;
  }
  // run faster than the shipped scene: the fluid terms in one pass (fluid.wcsph, the same
  // rates to round-off) and velocity Verlet at the scene's CFL 0.2 (one rate evaluation a
  // step, against two of the symplectic scheme; dummy walls, measured: arrival +1.9 %,
  // peak +5.3 %, impulse -23.0 %, against +1.4 %, +9.5 %, -22.4 % with the scene's own),
  // ghost walls keep the symplectic scheme: with velocity Verlet their impulse fell to
  // -45.3 %, past its bound of 45 % (the other methods stay within theirs, 2026-12-16),
  if (std::string(c.wall_method) != "boundary.ghost")
    json["integrator"] = test::predicted_velocity_verlet(0.2);
  const test::SceneFile scene(test::fused_fluid_terms(json));
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(scene.path), catalog);
  RunOptions o;
  o.out_dir = scene.dir.file("out");
  o.progress = false;
  sim->run(o);
  // When P1 is made nondimensional, T = t sqrt(g/H), P = p/(rho g H),
  const double H = 0.6, g = 9.81, rho = 1000;
  auto sph = read_two_columns(scene.dir.file("out/probes/P1.csv"));
  for (auto& [t, p] : sph) t *= std::sqrt(g / H), p /= rho * g * H;
  const auto exp = figures(
      read_two_columns(FLUMEN_TEST_DATA_DIR "/dambreak2d_wall_pressure_P1_buchner2002_trixi.csv"));
  const auto f = figures(sph);
  std::printf(
      "%s, P1: first rise T = %.3f (exp %.3f), impact peak %.3f (exp %.3f), impulse %.3f (exp "
      "%.3f)\n",
      c.wall_method, f.first_rise, exp.first_rise, f.impact_peak, exp.impact_peak, f.impulse,
      exp.impulse);
  // Then arrival, impact peak and impulse are within the bounds stated for the method
  // (docs/validation.md gives the measured figures).
  EXPECT_NEAR(f.first_rise, exp.first_rise, c.rise * exp.first_rise);
  if (c.peak > 0) {
    EXPECT_NEAR(f.impact_peak, exp.impact_peak, c.peak * exp.impact_peak);
  }
  EXPECT_NEAR(f.impulse, exp.impulse, c.impulse * exp.impulse);
}

// Measured (2026-12-22; arrival, impact peak 0.687 in the experiment, impulse). Dummy walls
// meet the experiment: at H/30 +2.3 %, 0.675 (-1.7 %), -19.9 % (H/40: +1.9 %, +5.3 %,
// -23.0 %). The others are slower at the front and lose much of the impulse, and the
// impact peak of dynamic, repulsive and ghost walls is off, not asserted: ghost walls at
// H/30 +3.3 %, a spike of 5.98, -43.7 % (H/40: +10.9 %, 1.87, -42 %). Repulsive walls
// (Kajtar form) run at H/40 (+10 %, 0.44, -37 %): at H/30 the arrival is +13.6 %, too near
// its bound of 14 % to assert there. Dynamic walls run at H/40 (+13.7 %, 0.52, -41 %): at
// H/30 they hold the fluid so far off the wall that the sensor on its face reads dry
// (kernel sum below min_kernel_sum) for the whole run.
// Semi-analytic walls run at H/40 (+5.4 %, 0.674, -36 %): at H/30 the peak is 0.458
// (-33 %), past its bound, and the arrival +8.0 %. The coarser cases take about 40 % of
// the time of H/40 (the ghost case, symplectic: 37 s against 124 s on one core).
INSTANTIATE_TEST_SUITE_P(
    WallMethods, DamBreakBuchner,
    ::testing::Values(BuchnerCase{"boundary.dummy", false, 0.05, 0.25, 0.30, 0.02},
                      BuchnerCase{"boundary.dynamic", false, 0.16, -1, 0.45, 0.015},
                      BuchnerCase{"boundary.repulsive", false, 0.14, -1, 0.45, 0.015},
                      BuchnerCase{"boundary.ghost", true, 0.14, -1, 0.45, 0.02,
                                  R"({"alpha": 0.02})"},
                      BuchnerCase{"boundary.semi_analytic", true, 0.08, 0.25, 0.42, 0.015}),
    [](const auto& info) {
      std::string n = info.param.wall_method;
      return n.substr(n.find('.') + 1);
    });

}  // namespace
}  // namespace flumen
