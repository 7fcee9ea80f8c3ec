// Stability suite (issue 5): hard cases that must stay numerically sound, each with its
// pass criterion. Label `stability`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "simulation_support.hpp"
#include "stability_support.hpp"

namespace flumen {
namespace {

constexpr double kG = 9.81;

// Largest rise of the total energy between two samples, and overall, as fractions of
// `scale` (a dissipative scheme only loses energy; docs/physics/diagnostics.md 9.4).
struct EnergyRise {
  double step = 0, overall = 0;
};
EnergyRise energy_rise(const std::vector<double>& E, double scale) {
  EnergyRise r;
  for (std::size_t k = 1; k < E.size(); ++k) {
    r.step = std::max(r.step, (E[k] - E[k - 1]) / scale);
    r.overall = std::max(r.overall, (E[k] - E[0]) / scale);
  }
  return r;
}

// The mass column is the same sum of the same masses in the same order: it must not
// change at all.
void expect_mass_exact(const std::map<std::string, std::vector<double>>& c) {
  ASSERT_FALSE(c.at("mass").empty());
  for (double m : c.at("mass")) EXPECT_EQ(m, c.at("mass").front());
}

TEST(Stability, StillWaterTenSeconds) {
  // Given the shipped still-water tank (1 m x 0.5 m, dummy walls, dp = H/25),
  auto scene = test::shipped_scene("still_water2d.json");
  scene["run"]["end_time"] = 10.0;
  scene["probes"] = {{{"type", "probe.conservation"}, {"interval", 0.1}}};
  // When it runs for 10 s of physical time,
  test::CommandRun run;
  // (the fluid terms in one pass, fluid.wcsph: the same rates to round-off, faster)
  test::run_scene(test::fused_fluid_terms(scene), run);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  const auto& c = run.conservation;
  const double H = 0.5, W = 1.0, M = c.at("mass").front();
  double ke = 0, deviation = 0, lo = INFINITY, hi = -INFINITY, bottom = INFINITY;
  for (std::size_t k = 0; k < c.at("t").size(); ++k) {
    if (c.at("t")[k] >= 1.0) ke = std::max(ke, c.at("kinetic")[k]);
    deviation = std::max(deviation, c.at("density_deviation_max")[k]);
    lo = std::min(lo, c.at("min_x")[k]);
    hi = std::max(hi, c.at("max_x")[k]);
    bottom = std::min(bottom, c.at("min_y")[k]);
  }
  std::printf(
      "still water 10 s: largest kinetic energy after 1 s %.3e of M g H, largest |rho/rho0 - "
      "1| %.4f, fluid within x [%.4f, %.4f], lowest %.4f m\n",
      ke / (M * kG * H), deviation, lo, hi, bottom);
  // Then no particle left the tank, the water stays at rest and the density within 1 %.
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, W);
  EXPECT_GE(bottom, 0.0);
  EXPECT_LE(ke, 1e-6 * M * kG * H);  // measured 1.0e-7
  EXPECT_LE(deviation, 0.01);
  expect_mass_exact(c);
}

// The dam break of the regression tests, to T = t sqrt(2 g / L) = 8.7: the front hits
// the far wall (T = 4.6), runs up, plunges back and re-enters the water.
nlohmann::json long_dam_break() {
  auto scene = test::shipped_scene("dambreak2d.json");
  scene["run"]["end_time"] = 0.75;
  scene["probes"] = {{{"type", "probe.conservation"}, {"interval", 0.005}}};
  // (the fluid terms in one pass, fluid.wcsph: the same rates to round-off, faster)
  return test::fused_fluid_terms(scene);
}

void expect_dam_break_sound(const test::CommandRun& run, const char* label, double tank,
                            double max_step_rise, double max_overall_rise) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  const auto& c = run.conservation;
  const double L = 0.146, M = c.at("mass").front();
  const auto rise = energy_rise(c.at("energy"), M * kG * L);
  const double lo = *std::min_element(c.at("min_x").begin(), c.at("min_x").end());
  const double hi = *std::max_element(c.at("max_x").begin(), c.at("max_x").end());
  const double bottom = *std::min_element(c.at("min_y").begin(), c.at("min_y").end());
  std::printf(
      "%s: t = %.3f s, energy %.4f -> %.4f M g L, largest rise %.2e (one sample) %.2e "
      "(overall) of M g L; fluid within x [%.5f, %.5f], lowest %.5f (tank 0 .. %.3f)\n",
      label, c.at("t").back(), c.at("energy").front() / (M * kG * L),
      c.at("energy").back() / (M * kG * L), rise.step, rise.overall, lo, hi, bottom, tank);
  EXPECT_GE(c.at("t").back(), 0.69) << "T = 8 not reached";
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, tank);
  EXPECT_GE(bottom, 0.0);
  EXPECT_LE(rise.step, max_step_rise);
  EXPECT_LE(rise.overall, max_overall_rise);
  expect_mass_exact(c);
}

TEST(Stability, DamBreakThroughImpactAndReentry) {
  // Given the K&O dam break (L/40, dynamic walls),
  // When it runs through the impact, the plunging jet and its re-entry (T = 8.7),
  test::CommandRun run;
  test::run_scene(long_dam_break(), run);
  // Then every value stays finite (the guard), no particle crosses a wall, the mass is
  // exact and the energy never rises by more than the stated fraction.
  expect_dam_break_sound(run, "dam break L/40", 0.584, 1e-3, 1e-3);
}

TEST(Stability, CoarseDamBreakAtTheCflLimit) {
  // Given the same dam break with 10 particles across the column and CFL 0.3, the
  // upper end of the usual range (docs/physics/integration.md 3.4: 0.1-0.3, Monaghan & Kos 0.3),
  auto scene = long_dam_break();
  scene["discretisation"]["spacing"] = 0.0146;
  scene["integrator"]["cfl"] = 0.3;
  test::CommandRun run;
  test::run_scene(scene, run);
  expect_dam_break_sound(run, "dam break L/10, CFL 0.3", 0.584, 1e-3, 1e-3);
}

TEST(Stability, DropletOntoStillWater) {
  // Given the shipped droplet scene (0.1 m drop at 5 m/s into 0.2 m of water, 0.6 m tank),
  auto scene = test::shipped_scene("droplet2d.json");
  test::CommandRun run;
  test::run_scene(scene, run);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  const auto& c = run.conservation;
  const double deviation =
      *std::max_element(c.at("density_deviation_max").begin(), c.at("density_deviation_max").end());
  const double lo = *std::min_element(c.at("min_x").begin(), c.at("min_x").end());
  const double hi = *std::max_element(c.at("max_x").begin(), c.at("max_x").end());
  const double bottom = *std::min_element(c.at("min_y").begin(), c.at("min_y").end());
  const double top = *std::max_element(c.at("max_y").begin(), c.at("max_y").end());
  std::printf(
      "droplet: t = %.3f s, largest |rho/rho0 - 1| %.4f, fluid within x [%.4f, %.4f], y "
      "[%.4f, %.4f]\n",
      c.at("t").back(), deviation, lo, hi, bottom, top);
  // Then it runs to the end, no particle crosses the tank walls, the mass is exact, the
  // energy only falls and the density stays below the water-hammer compression of the
  // impact, rho c0 u / (rho c0^2) = u / c0 = 5.1 / 70 (the Ma = 0.1 bound of 3 % holds
  // for smooth flow, not at an impact).
  const double impact = std::sqrt(5.0 * 5.0 + 2 * kG * 0.05), c0 = 70.0;
  const auto rise = energy_rise(c.at("energy"), c.at("mass").front() * kG * 0.2);
  std::printf("droplet: largest energy rise %.2e (one sample) %.2e (overall) of M g H\n", rise.step,
              rise.overall);
  EXPECT_GE(c.at("t").back(), scene["run"]["end_time"].get<double>() - 0.01);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 0.6);
  EXPECT_GE(bottom, 0.0);
  EXPECT_LE(deviation, impact / c0);
  EXPECT_LE(rise.step, 1e-3);
  EXPECT_LE(rise.overall, 1e-3);
  expect_mass_exact(c);
}

// Particle clumping of a free patch: the fraction of particles whose nearest neighbour is
// closer than dp/2 (a regular set, even strained, has none; the tensile instability
// pairs particles up), and the smallest nearest-neighbour distance in dp.
struct Clumping {
  double fraction = 0, min_distance = 0;
};
Clumping clumping(const ParticleSnapshot& s, double dp) {
  const std::size_t n = s.id.size();
  std::vector<double> nearest(n, INFINITY);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d =
          std::hypot(s.position[i][0] - s.position[j][0], s.position[i][1] - s.position[j][1]);
      nearest[i] = std::min(nearest[i], d);
      nearest[j] = std::min(nearest[j], d);
    }
  const auto close =
      std::count_if(nearest.begin(), nearest.end(), [&](double d) { return d < 0.5 * dp; });
  return {double(close) / n, *std::min_element(nearest.begin(), nearest.end()) / dp};
}

struct TensileCase {
  const char* name;
  const char* correction;  // nullptr: none
  double min_fraction, max_fraction;
};

class TensileInstability : public ::testing::TestWithParam<TensileCase> {};

TEST_P(TensileInstability, RotatingSquarePatch) {
  const auto& c = GetParam();
  // Given the rotating square patch (negative pressure inside, cubic spline h = 1.3 dp,
  // density diffusion), with or without a correction,
  auto scene = test::shipped_scene("rotating_square2d.json");
  if (c.correction) scene["components"].push_back({{"type", c.correction}});
  // When it turns for 2 s (a third of a revolution),
  const auto s = test::run_to_snapshot(scene);
  const auto d = clumping(s, 0.02);
  std::printf(
      "rotating square, %s: %.3f of the particles have a neighbour closer than dp/2, smallest "
      "distance %.3f dp (t = %.2f s)\n",
      c.name, d.fraction, d.min_distance, s.time);
  // Then without a correction the particles pair up; with artificial stress they do not.
  EXPECT_GE(d.fraction, c.min_fraction);
  EXPECT_LE(d.fraction, c.max_fraction);
}

// Measured (fraction after 2 s): none 0.72, artificial stress 0.026. Particle shifting
// (Lind et al. 2012, A = 2) does not keep this patch regular (0.21, and 0.22-0.36 in
// the variants tried; docs/validation.md); it is not asserted here.
INSTANTIATE_TEST_SUITE_P(Stability, TensileInstability,
                         ::testing::Values(TensileCase{"plain", nullptr, 0.3, 1.0},
                                           TensileCase{"artificial_stress",
                                                       "correction.artificial_stress", 0.0, 0.05}),
                         [](const auto& info) { return std::string(info.param.name); });

// The byte count of each DataArray of a VTK frame (its UInt32 size header), or an empty
// vector if any array is malformed or shorter than its header says.
std::vector<std::uint32_t> frame_array_sizes(const std::string& vtp) {
  std::vector<std::uint32_t> sizes;
  for (const auto& array : test::frame_arrays(vtp)) {
    if (!array.complete) return {};
    sizes.push_back(static_cast<std::uint32_t>(array.bytes.size()));
  }
  return sizes;
}

TEST(Stability, SemiAnalyticGammaOfAParticleThrownThroughTheSupportIsRestored) {
  // Given one particle at dp/2 above the floor of a semi-analytic tank, moving down at
  // 3 m/s with a fixed step of 0.6 dp / 3 m/s (velocity Verlet with the predicted rates, the
  // SPHERIC scene's scheme): it crosses the floor, is reflected and thrown out of the
  // wall's support within three steps, too fast for the path integral of gamma,
  const double dp = 0.02;
  auto scene = [&](double reset) {
    return nlohmann::json{
        {"dimension", 2},
        {"discretisation", {{"spacing", dp}, {"smoothing_ratio", 1.3}}},
        {"domain", {{"min", {-0.2, -0.2}}, {"max", {1.2, 1.2}}}},
        {"geometry",
         {{{"type", "fluid_box"},
           {"min", {0.49, 0}},
           {"max", {0.51, dp}},
           {"velocity", {0, -3}},
           {"hydrostatic", false}},
          {{"type", "wall_box"}, {"min", {0, 0}}, {"max", {1, 1}}, {"open_top", true}}}},
        {"kernel", {{"type", "kernel.wendland_c2"}}},
        {"eos", {{"type", "eos.tait"}, {"sound_speed", 20}}},
        {"integrator",
         {{"type", "integrator.velocity_verlet"}, {"predict", true}, {"fixed_time_step", 0.004}}},
        {"components",
         {{{"type", "fluid.wcsph"}},
          {{"type", "boundary.semi_analytic"},
           {"alpha", 0.02},
           {"check_interval", 1},
           {"gamma_reset", reset}}}},
        {"run", {{"end_time", 0.02}}}};
  };
  auto drift = [&](double reset) {
    const test::TempDir dir;
    test::run_scene(scene(reset), dir);
    return test::read_probe(dir.file("out/probes/semi_analytic_gamma.csv"));
  };
  // then with gamma_reset's default the closed form restores its gamma at the next check
  // (the last two checks: no drift at all), each restoration counted,
  const auto kept = drift(0.01);
  ASSERT_EQ(kept.at("max_drift").size(), 5u);
  EXPECT_LT(kept.at("max_drift")[3], 1e-12);
  EXPECT_LT(kept.at("max_drift")[4], 1e-12);
  EXPECT_GE(kept.at("reset_total").back(), 1);
  // while without it the particle keeps the wrong gamma (1.66 measured, its rates scaled
  // by 1/gamma = 0.6 away from any wall) for good.
  const auto lost = drift(0);
  EXPECT_GT(lost.at("max_drift").back(), 0.1);
  EXPECT_EQ(lost.at("reset_total").back(), 0);
}

TEST(Stability, TooLargeFixedTimeStepStopsWithTheGuardsMessage) {
  // Given the dam break with a fixed time step 40 times the stable one and a frame
  // every millisecond,
  auto scene = test::shipped_scene("dambreak2d.json");
  scene["integrator"]["fixed_time_step"] = 0.001;
  scene["output"]["frame_interval"] = 0.001;
  test::CommandRun run;
  test::run_scene(scene, run);
  // Then the run stops with exit code 3 and a message naming the step, the particle and
  // the field,
  std::printf("%s", run.result.output.c_str());
  EXPECT_EQ(run.result.exit_code, 3);
  EXPECT_NE(run.result.output.find("run stopped: step "), std::string::npos);
  EXPECT_NE(run.result.output.find("particle id "), std::string::npos);
  EXPECT_TRUE(run.result.output.find("non-finite") != std::string::npos ||
              run.result.output.find("left the domain") != std::string::npos);
  // (a non-finite density, pressure or velocity also says where the particle is)
  if (run.result.output.find("non-finite density") != std::string::npos ||
      run.result.output.find("non-finite pressure") != std::string::npos ||
      run.result.output.find("non-finite velocity") != std::string::npos) {
    EXPECT_NE(run.result.output.find(" at position ("), std::string::npos);
  }
  // every frame written before decodes completely, one value per particle,
  std::size_t frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(run.out.path() / "frames")) {
    std::ifstream f(e.path());
    const std::string vtp((std::istreambuf_iterator<char>(f)), {});
    const auto at = vtp.find("NumberOfPoints=\"");
    ASSERT_NE(at, std::string::npos) << e.path();
    const std::size_t n = std::stoul(vtp.substr(at + 16));
    const auto sizes = frame_array_sizes(vtp);
    // The per-particle arrays (position, velocity, density, ...) hold n values each; the
    // field data (the time) one.
    const auto per_particle =
        std::count_if(sizes.begin(), sizes.end(), [&](std::uint32_t b) { return b >= n; });
    EXPECT_GE(per_particle, 5) << e.path();
    for (auto bytes : sizes) {
      if (bytes >= n) {
        EXPECT_EQ(bytes % n, 0u) << e.path();
      }
    }
    EXPECT_NE(vtp.find("</VTKFile>"), std::string::npos) << e.path();
    ++frames;
  }
  EXPECT_GE(frames, 2u);
  // The state that failed the guard is kept beside the frames, with every field, and the
  // log says where.
  const auto failed = run.out.path() / "failed_step.vtp";
  ASSERT_TRUE(std::filesystem::exists(failed));
  EXPECT_NE(run.result.output.find("the state that failed the guard"), std::string::npos);
  std::ifstream f(failed);
  const std::string vtp((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(vtp.find("</VTKFile>"), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"acceleration\""), std::string::npos);
}

}  // namespace
}  // namespace flumen
