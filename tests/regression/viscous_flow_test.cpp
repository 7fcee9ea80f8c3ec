// Start-up of plane Poiseuille and Couette flow (Morris, Fox & Zhu 1997) with laminar
// viscosity, no-slip dummy walls and a periodic domain, against the series solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "flumen/simulation.hpp"
#include "simulation_support.hpp"

namespace flumen {
namespace {

constexpr double kL = 1e-3, kNu = 1e-6, kF = 2e-4, kV0 = 2.5e-5;

// Morris et al. (1997) eq. 21: Poiseuille start-up between plates at y = 0 and L.
double poiseuille(double y, double t) {
  const double pi = std::numbers::pi;
  double u = kF / (2 * kNu) * y * (kL - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    u -= 4 * kF * kL * kL / (kNu * pi * pi * pi * k * k * k) * std::sin(pi * y * k / kL) *
         std::exp(-k * k * pi * pi * kNu * t / (kL * kL));
  }
  return u;
}

// Morris et al. (1997) eq. 22: Couette start-up, upper plate at V0 from t = 0.
double couette(double y, double t) {
  const double pi = std::numbers::pi;
  double u = kV0 * y / kL;
  for (int n = 1; n <= 400; ++n)
    u += 2 * kV0 / (n * pi) * (n % 2 ? -1.0 : 1.0) * std::sin(n * pi * y / kL) *
         std::exp(-kNu * n * n * pi * pi * t / (kL * kL));
  return u;
}

// Columns y, u(0.0225), u(0.045), u(0.1125), u(0.225), u(1) of the reference files.
std::vector<std::vector<double>> read_reference(const std::string& name) {
  std::ifstream in(std::string(FLUMEN_TEST_DATA_DIR) + "/" + name);
  std::vector<std::vector<double>> rows;
  std::string line, cell;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    std::stringstream s(line);
    rows.emplace_back();
    while (std::getline(s, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  return rows;
}

struct FlowCase {
  const char* scene;
  const char* reference;
  double (*exact)(double, double);
  // Velocity scale of the error: the centreline speed u(L/2, t) at that time (0), or a
  // fixed speed (Couette: the steady centreline speed V0/2; at early times the
  // centreline has not moved yet).
  double scale;
};

class ViscousStartUp : public ::testing::TestWithParam<FlowCase> {};

// RMS of u - u_exact over the fluid particles at time t, relative to the exact
// centreline speed u_exact(L/2, t), for spacing dp (plates 4 dp thick).
double relative_l2(const FlowCase& c, double dp, double t) {  // t: the end time asked
  auto json = test::shipped_scene(c.scene);
  json["discretisation"]["spacing"] = dp;
  json["geometry"][1]["min"][1] = -4 * dp;
  json["geometry"][2]["max"][1] = kL + 4 * dp;
  json["domain"]["min"][1] = -5 * dp;
  json["domain"]["max"][1] = kL + 5 * dp;
  json["run"]["end_time"] = t;
  // Run faster than the shipped scene: velocity Verlet at the scene's CFL 0.5 (one rate
  // evaluation a step, against two of the symplectic scheme; the viscous limit binds).
  // Measured at L/40, t = 0.0225, 0.1125, 1: Poiseuille 0.0049, 0.0055, 0.0115 both ways;
  // Couette 0.0057, 0.0054, 0.0005 against 0.0049, 0.0052, 0.0005 (2026-12-16).
  json["integrator"] = test::predicted_velocity_verlet(0.5);
  const auto s = test::run_to_snapshot(json);
  // The run ends at the first step at or after t: compare with the exact profile then.
  EXPECT_NEAR(s.time, t, 0.01 * t);
  t = s.time;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.kind[i] != 0) continue;
    const double e = s.velocity[i][0] - c.exact(s.position[i][1], t);
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n) / (c.scale > 0 ? c.scale : std::abs(c.exact(0.5 * kL, t)));
}

TEST_P(ViscousStartUp, VelocityProfileAgainstSeriesSolution) {
  const auto& c = GetParam();
  // Given the series solution, checked against the reference file at its grid points,
  for (const auto& row : read_reference(c.reference)) {
    const double times[5] = {0.0225, 0.045, 0.1125, 0.225, 1.0};
    for (int k = 0; k < 5; ++k)
      ASSERT_NEAR(c.exact(row[0], times[k]), row[k + 1], 1e-11) << "y = " << row[0];
  }
  // When the flow starts from rest at dp = L/10, L/20, L/40 (L/40 the CI resolution),
  const double spacings[3] = {kL / 10, kL / 20, kL / 40}, times[3] = {0.0225, 0.1125, 1.0};
  double l2[3][3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) l2[r][k] = relative_l2(c, spacings[r], times[k]);
  std::printf("%s: RMS error of u(y) / %s\n  dp       t = 0.0225  0.1125   1.0\n", c.scene,
              c.scale > 0 ? "steady centreline speed" : "centreline speed at t");
  for (int r = 0; r < 3; ++r)
    std::printf("  L/%-4.0f   %.4f     %.4f   %.4f\n", kL / spacings[r], l2[r][0], l2[r][1],
                l2[r][2]);
  for (int k = 0; k < 3; ++k)
    std::printf("  observed order at t = %g: %.2f (L/10 -> L/20), %.2f (L/20 -> L/40)\n", times[k],
                std::log2(l2[0][k] / l2[1][k]), std::log2(l2[1][k] / l2[2][k]));
  // Then at the finest resolution the error is within 2 % of the velocity scale at
  // every time.
  for (int k = 0; k < 3; ++k) EXPECT_LE(l2[2][k], 0.02) << "t = " << times[k];
}

INSTANTIATE_TEST_SUITE_P(
    Morris1997, ViscousStartUp,
    ::testing::Values(FlowCase{"poiseuille2d.json", "analytic_poiseuille_startup_morris1997.csv",
                               poiseuille, 0.0},
                      FlowCase{"couette2d.json", "analytic_couette_startup_morris1997.csv", couette,
                               0.5 * kV0}),
    [](const auto& info) {
      return std::string(info.param.scene).substr(0, std::string(info.param.scene).find('2'));
    });

}  // namespace
}  // namespace flumen
