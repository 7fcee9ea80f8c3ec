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

TEST(DamBreakBuchner, PressureAtP1) {
  // Given the shipped scene (H = 0.6 m, dp = H/40, dummy walls, free-slip viscosity),
  auto json = test::shipped_scene("dambreak2d_buchner.json");
  json["probes"] = nlohmann::json::array({json["probes"][0]});
  const test::SceneFile scene(json);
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
      "P1: first rise T = %.3f (exp %.3f), impact peak %.3f (exp %.3f), impulse %.3f (exp %.3f)\n",
      f.first_rise, exp.first_rise, f.impact_peak, exp.impact_peak, f.impulse, exp.impulse);
  // Then the arrival is within 5 %, the impact peak within 25 % and the impulse within
  // 30 % of the experiment (measured: +1.6 %, +9 %, -22 %; see docs/validation.md).
  EXPECT_NEAR(f.first_rise, exp.first_rise, 0.05 * exp.first_rise);
  EXPECT_NEAR(f.impact_peak, exp.impact_peak, 0.25 * exp.impact_peak);
  EXPECT_NEAR(f.impulse, exp.impulse, 0.30 * exp.impulse);
}

}  // namespace
}  // namespace flumen
