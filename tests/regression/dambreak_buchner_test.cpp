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
  const char* extra = nullptr;  // JSON object merged into the wall component (components/4)
};

class DamBreakBuchner : public ::testing::TestWithParam<BuchnerCase> {};

TEST_P(DamBreakBuchner, PressureAtP1) {
  const auto& c = GetParam();
  // Given the shipped scene (H = 0.6 m, dp = H/40, free-slip viscosity) with the walls
  // under test,
  auto json = test::shipped_scene("dambreak2d_buchner.json");
  json["probes"] = nlohmann::json::array({json["probes"][0]});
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

// Dummy walls (measured +1.6 %, +9 %, -22 %) meet the experiment; the others are slower
// at the front and lose much of the impulse, and the impact peak of dynamic and ghost walls
// is off (0.52, 1.87 against 0.69), not asserted: measured arrival +13.7 %, +10.9 %,
// impulse -41 %, -42 %. Semi-analytic walls: arrival +5.4 %, peak 0.674 (-2 %), impulse
// -36 % (2026-12-17, the consistent form on every wall; before, on the right wall the
// standard one and a spike of 4.26). Repulsive walls (Kajtar form): arrival +10 %, peak
// 0.44 (-35 %), impulse -37 % (Kos form: +17.5 %, 0.48, -31 %).
INSTANTIATE_TEST_SUITE_P(
    WallMethods, DamBreakBuchner,
    ::testing::Values(BuchnerCase{"boundary.dummy", false, 0.05, 0.25, 0.30},
                      BuchnerCase{"boundary.dynamic", false, 0.16, -1, 0.45},
                      BuchnerCase{"boundary.repulsive", false, 0.14, -1, 0.45},
                      BuchnerCase{"boundary.ghost", true, 0.14, -1, 0.45, R"({"alpha": 0.02})"},
                      BuchnerCase{"boundary.semi_analytic", true, 0.08, 0.25, 0.42}),
    [](const auto& info) {
      std::string n = info.param.wall_method;
      return n.substr(n.find('.') + 1);
    });

}  // namespace
}  // namespace flumen
