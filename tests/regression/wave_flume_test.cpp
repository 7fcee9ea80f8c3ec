// The wave flume (issue 14, seed 4.1): piston and flap wavemakers against Biesel's transfer
// function, the linear dispersion relation, the damping zone's reflection, the mean level
// over 30 periods and second-order generation, at a resolution CI affords (d/dp = 10, or
// 15 for kd = 2; docs/validation/waves.md has the finer runs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>

#include "flumen/simulation.hpp"
#include "regression/wave_analysis.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

constexpr double kDepth = 0.5, kG = 9.81, kPi = std::numbers::pi;

// Linear theory, written out here independently of the plugin (docs/physics/waves.md 6.4-6.6).
double wave_number(double omega) {
  double k = omega * omega / kG;  // deep water start, then Newton
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * kDepth);
    k -= (kG * k * t - omega * omega) / (kG * t + kG * k * kDepth * (1 - t * t));
  }
  return k;
}
double group_velocity(double omega, double k) {
  return omega / (2 * k) * (1 + 2 * k * kDepth / std::sinh(2 * k * kDepth));
}

// A flume built from configs/waveflume2d.json: paddle face at x = 0, still water 0.5 m
// deep up to the end of the damping zone, gauges at `gauges` (m).
struct Flume {
  std::string paddle = "wavemaker.piston";
  double period = 1.6254, height = 0.06;
  int order = 1;
  double dp = 0.05;
  // The damping zone: one wavelength at kd = 1 (the shipped scene's 5-9.7 m is 1.5).
  double zone_start = 5, zone_end = 8.2;
  std::vector<double> gauges;
  double end_time = 16;
  std::string walls = "boundary.dummy";  // ghost and semi-analytic: one marker layer
};

struct FlumeRun {
  std::map<double, test::GaugeRecord> gauge;
  double initial_mass = 0, final_mass = 0;
  std::size_t initial_fluid = 0, final_fluid = 0;
  double final_min_x = 0;    // the fluid's, at the end (m)
  long wall_crossings = -1;  // boundary.ghost's guard: reflections of fluid that crossed a wall
  double omega = 0, k = 0, cg = 0, ramp = 0;
};

std::string gauge_name(double x) {
  return "gauge_" + std::to_string(int(std::lround(x * 1000)));
}

FlumeRun run_flume(const Flume& f) {
  auto json = test::shipped_scene("waveflume2d.json");
  json["discretisation"]["spacing"] = f.dp;
  json["geometry"][0]["max"][0] = f.zone_end;
  json["geometry"][1]["max"][0] = f.zone_end;
  json["domain"]["max"][0] = f.zone_end + 0.3;
  auto& maker = json["components"][5];
  maker = {{"type", f.paddle},
           {"object", "paddle"},
           {"wave_height", f.height},
           {"period", f.period},
           {"ramp_periods", 2}};
  if (f.order != 1) maker["order"] = f.order;
  json["components"][4]["type"] = f.walls;
  if (f.walls != "boundary.dummy" && f.walls != "boundary.dynamic")
    json["geometry"][1]["layers"] = 1;
  json["components"][6]["x_start"] = f.zone_start;
  json["components"][6]["x_end"] = f.zone_end;
  json["probes"] = nlohmann::json::array();
  for (double x : f.gauges)
    json["probes"].push_back(
        {{"type", "probe.wave_gauge"}, {"name", gauge_name(x)}, {"x", x}, {"interval", 0.01}});
  json["run"]["end_time"] = f.end_time;
  json["integrator"] = test::predicted_velocity_verlet(0.2);
  const test::SceneFile scene(test::fused_fluid_terms(json));
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(scene.path), catalog);
  // The fluid's mass summed in a fixed order (the masses sorted): the particles are
  // reordered by cell during the run, and the sum must not depend on their order.
  auto fluid_mass = [](const ParticleSnapshot& s, std::size_t& count) {
    std::vector<double> m;
    for (std::size_t i = 0; i < s.id.size(); ++i)
      if (s.kind[i] == 0) m.push_back(s.mass[i]);
    std::sort(m.begin(), m.end());
    count = m.size();
    double sum = 0;
    for (double v : m) sum += v;
    return sum;
  };
  FlumeRun r;
  r.initial_mass = fluid_mass(sim->snapshot(), r.initial_fluid);
  RunOptions o;
  o.out_dir = scene.dir.file("out");
  o.progress = false;
  sim->run(o);
  const auto end = sim->snapshot();
  r.final_mass = fluid_mass(end, r.final_fluid);
  r.final_min_x = INFINITY;
  for (std::size_t i = 0; i < end.id.size(); ++i)
    if (end.kind[i] == 0) r.final_min_x = std::min(r.final_min_x, end.position[i][0]);
  if (f.walls == "boundary.ghost") {
    std::ifstream in(scene.dir.file("out/probes/ghost_wall_crossings.csv"));
    std::string line;
    r.wall_crossings = 0;
    while (std::getline(in, line))
      if (!line.empty() && line[0] != 't')
        r.wall_crossings = std::stol(line.substr(line.find(',') + 1));
  }
  for (double x : f.gauges)
    r.gauge[x] = test::read_gauge(scene.dir.file("out/probes/" + gauge_name(x) + ".csv"));
  r.omega = 2 * kPi / f.period;
  r.k = wave_number(r.omega);
  r.cg = group_velocity(r.omega, r.k);
  r.ramp = 2 * f.period;
  return r;
}

// The first window of `waves` periods after the whole train has reached the gauge:
// t0 = T_r + x/c_g + 2T (docs/physics/waves.md 6.10).
test::GaugeRecord first_window(const FlumeRun& r, double x, double waves) {
  const double T = 2 * kPi / r.omega, t0 = r.ramp + x / r.cg + 2 * T;
  return test::window(r.gauge.at(x), t0, t0 + waves * T);
}

// Height at the gauges of 2, 3 and 4 depths from the paddle against Biesel's H (the asked
// height): first harmonic and zero-up-crossing mean over 5 waves, both within `tolerance`.
void expect_biesel_height(const FlumeRun& r, double height, double tolerance, const char* label) {
  for (double x : {2 * kDepth, 3 * kDepth, 4 * kDepth}) {
    const auto w = first_window(r, x, 5);
    ASSERT_GT(w.t.size(), 100u) << "the run ends before the window at x = " << x;
    const auto fit = test::harmonic_fit(w, r.omega);
    const auto zc = test::zero_up_crossing_height(w);
    std::printf("%s: x = %.2f m (%.0f d): H1/H = %.3f, H_zc/H = %.3f over %d waves\n", label, x,
                x / kDepth, fit.height() / height, zc.mean / height, zc.count);
    EXPECT_NEAR(fit.height() / height, 1.0, tolerance) << label << ", first harmonic at x = " << x;
    EXPECT_GE(zc.count, 4) << label;
    EXPECT_NEAR(zc.mean / height, 1.0, tolerance) << label << ", zero-crossing mean at x = " << x;
  }
}

// Piston, kd = 1.0 (T = 1.6254 s, H = 0.06 m, H/L = 0.019, H/dp = 1.2, d/dp = 10) for 30
// periods in a flume with a damping zone of one wavelength (5-8.2 m); one run (ctest runs
// each test in a process of its own) for five checks. Measured 2026-12-22 against the
// shipped zone of 1.5 wavelengths (5-9.7 m): R = 0.020 against 0.018, k -1.80 % against
// -2.02 %, H1/H at 2, 3, 4 d 0.997, 0.995, 0.982 against 0.981, 0.971, 0.978, largest
// mean-level offset 1.79 against 2.01 mm; 67 s against 80 s on one core.
TEST(WaveFlume, PistonKd1Over30Periods) {
  Flume f;
  const double xr = 2.0 + kPi / 8;  // 2 m + L/4: the reflection pair with 2 m
  f.gauges = {1.0, 1.5, 2.0, xr, 4.0};
  f.end_time = 30 * f.period;
  const FlumeRun r = run_flume(f);
  const double T = f.period;

  // 1. Height at 2, 3 and 4 depths against Biesel.
  expect_biesel_height(r, f.height, 0.10, "piston kd = 1.0");

  // 2. Wavelength and phase speed from the phase lag of the first harmonic between x = 2
  // and 4 m (the evanescent modes have died out at 4 d), within 3 % of w^2 = g k tanh(kd).
  // Both windows hold whole periods and the phases refer to t = 0.
  const auto f2 = test::harmonic_fit(first_window(r, 2.0, 5), r.omega);
  const auto f4 = test::harmonic_fit(first_window(r, 4.0, 5), r.omega);
  const double k = test::measured_wave_number(f2.z[0], f4.z[0], 2.0, 4.0, r.k);
  std::printf("kd = 1.0: k = %.4f 1/m against %.4f (%+.2f %%), phase speed %.4f m/s against %.4f\n",
              k, r.k, 100 * (k / r.k - 1), r.omega / k, r.omega / r.k);
  EXPECT_NEAR(k / r.k, 1.0, 0.03) << "wave number";

  // 3. Reflection from the damping zone over the last 10 periods, when the reflected train
  // fills the flume, from the pair 2 m and 2 m + L/4 (Goda & Suzuki 1976).
  const double t1 = 30 * T, t0 = t1 - 10 * T;
  const auto fa = test::harmonic_fit(test::window(r.gauge.at(2.0), t0, t1), r.omega);
  const auto fb = test::harmonic_fit(test::window(r.gauge.at(xr), t0, t1), r.omega);
  const auto s = test::separate_waves(fa.z[0], fb.z[0], 2.0, xr, r.k, -r.k);
  const double R = std::abs(s.b) / std::abs(s.a);
  std::printf("kd = 1.0: incident H = %.4f m, reflected %.4f m, R = %.3f\n", 2 * std::abs(s.a),
              2 * std::abs(s.b), R);
  EXPECT_LE(R, 0.10) << "reflection coefficient";

  // 4. The mean level at every gauge (the fit's mean over each 5-period window) within 1 %
  // of the depth for 30 periods.
  double worst = 0;
  for (const auto& [x, g] : r.gauge)
    for (int w = 0; w < 6; ++w) {
      const auto fit = test::harmonic_fit(test::window(g, 5 * w * T, 5 * (w + 1) * T), r.omega);
      worst = std::max(worst, std::abs(fit.mean));
      EXPECT_LT(std::abs(fit.mean), 0.01 * kDepth)
          << "mean level at x = " << x << ", periods " << 5 * w << "-" << 5 * (w + 1);
    }
  std::printf("kd = 1.0: largest mean-level offset over 30 periods %.2f mm (%.2f %% of d)\n",
              1000 * worst, 100 * worst / kDepth);

  // 5. Mass exactly that of t = 0: every fluid particle kept, each of constant mass.
  EXPECT_EQ(r.final_fluid, r.initial_fluid);
  EXPECT_EQ(r.final_mass, r.initial_mass);
}

// Piston at kd = 0.5 (T = 2.9510 s, H = 0.05 m: H/d = 0.1, H/L = 0.008; d/dp = 10) and
// kd = 2.0 (T = 1.0216 s, H = 0.03 m, H/L = 0.019; d/dp = 15, H/dp = 0.9). At kd = 2,
// measured 2026-12-22: H1/H = 0.992, 0.985, 0.973 at 2, 3, 4 d (H_zc/H 1.001, 0.972, 0.967),
// 41 s on one core beside another test; at d/dp = 20 (the earlier CI resolution) 0.989,
// 0.971, 0.951 in 95 s.
TEST(WaveFlume, PistonKd05HeightMatchesBiesel) {
  Flume f;
  f.period = 2.9510, f.height = 0.05;
  f.zone_start = 3.0, f.zone_end = 9.3;  // one wavelength of damping
  f.gauges = {1.0, 1.5, 2.0};
  f.end_time = 2 * f.period + 2.0 / 1.97 + 7 * f.period + 0.2;
  const auto r = run_flume(f);
  expect_biesel_height(r, f.height, 0.10, "piston kd = 0.5");
}

TEST(WaveFlume, PistonKd2HeightMatchesBiesel) {
  Flume f;
  f.period = 1.0216, f.height = 0.03, f.dp = 0.5 / 15;
  f.zone_start = 2.5, f.zone_end = 4.9;
  f.gauges = {1.0, 1.5, 2.0};
  f.end_time = 2 * f.period + 2.0 / 0.88 + 7 * f.period + 0.2;
  const auto r = run_flume(f);
  expect_biesel_height(r, f.height, 0.10, "piston kd = 2.0");
}

// Flap hinged at the bed, kd = 1.0, H = 0.06 m (stroke at the still-water level S0 = H/0.528).
// Measured 2026-12-22 with one wavelength of damping: H1/H = 0.985, 1.003, 0.994 at 2, 3, 4 d.
TEST(WaveFlume, FlapKd1HeightMatchesBiesel) {
  Flume f;
  f.paddle = "wavemaker.flap";
  f.gauges = {1.0, 1.5, 2.0};
  f.end_time = 2 * f.period + 2.0 / 1.5 + 7 * f.period + 0.2;
  const auto r = run_flume(f);
  expect_biesel_height(r, f.height, 0.10, "flap kd = 1.0");
}

// Ghost walls with the paddle of the shipped scene at d/dp = 10: the paddle (0.1 m) is
// thinner than the reach of the crossing guard (support 0.15 m), so fluid in front of its
// face lies within reach of its back face too. Only the nearest face of an object decides
// whether a particle crossed it; before that, the first step threw the fluid column at the
// paddle through it. Over the ramp (1 s, 0.6 T), no fluid gets behind the paddle's face
// (|X| <= S0/2 = 0.031 m) and the guard reflects nothing: the ghosts hold the fluid off.
TEST(WaveFlume, GhostWallsKeepTheFluidInFrontOfAPaddleThinnerThanTheirReach) {
  Flume f;
  f.walls = "boundary.ghost";
  f.end_time = 1.0;
  const auto r = run_flume(f);
  const double half_stroke = 0.5 * 0.06 / 0.982;
  std::printf("ghost walls: fluid from x = %.4f m, %ld crossings\n", r.final_min_x,
              r.wall_crossings);
  EXPECT_GT(r.final_min_x, -half_stroke);
  EXPECT_EQ(r.wall_crossings, 0);
  EXPECT_EQ(r.final_fluid, r.initial_fluid);
}

// Second-order generation (Madsen 1971): at kd = 1.0 with H = 0.1 m (H/L = 0.032, so the
// second harmonic is large enough to measure at d/dp = 10), the second harmonic at five
// gauges from 2.5 to 4 m (across half the beat length 2 pi/(k2 - 2k) = 3 m) is split by
// least squares into the part bound to the first harmonic (beta Z1(x)^2) and the free
// wave (F e^{-i k2 x}, (2w)^2 = g k2 tanh(k2 d)). The free one must be smaller with order 2 than
// with order 1; for order 1 the theory gives the free amplitude m1(k2 d) A2 = 1.93 x 0.51 = 0.98
// mm. The fit is over 3 periods (6 of the second harmonic); measured 2026-12-22: free 2.12
// mm with order 1, 0.71 mm with order 2 (bound 5.63, 5.89 mm), in 45 s on one core (81 s
// over 5 periods).
TEST(WaveFlume, SecondOrderPaddleSuppressesTheFreeSecondHarmonic) {
  const std::vector<double> xs = {2.5, 2.875, 3.25, 3.625, 4.0};
  double free_amplitude[2] = {0, 0};
  for (int order : {1, 2}) {
    Flume f;
    f.height = 0.1, f.order = order;
    // The shipped zone of 1.5 wavelengths: with one (8.2 m) the reflected second harmonic
    // blurs the split (measured: free 2.55 and 1.43 mm).
    f.zone_end = 9.7;
    f.gauges = xs;
    const double w2 = 2 * 2 * kPi / f.period, k2 = wave_number(w2), cg2 = group_velocity(w2, k2);
    // The free second harmonic travels at its own, slower group velocity.
    const double t0 = 2 * f.period + xs.back() / cg2 + 2 * f.period, t1 = t0 + 3 * f.period;
    f.end_time = t1 + 0.1;
    const auto r = run_flume(f);
    std::vector<std::complex<double>> z1, z2;
    for (double x : xs) {
      const auto fit = test::harmonic_fit(test::window(r.gauge.at(x), t0, t1), r.omega, 3);
      z1.push_back(fit.z[0]);
      z2.push_back(fit.z[1]);
    }
    const double h1 = 2 * std::abs(z1.front());
    const auto s = test::bound_and_free(z1, z2, xs, k2);
    free_amplitude[order - 1] = std::abs(s.b);
    std::printf(
        "order %d: H1 = %.4f m at %.1f m; second harmonic over %.1f-%.1f m: bound %.2f "
        "mm, free %.2f mm\n",
        order, h1, xs.front(), xs.front(), xs.back(), 1000 * std::abs(s.a), 1000 * std::abs(s.b));
  }
  // Stokes's bound amplitude for comparison (Dean & Dalrymple 1991, 11.2):
  // a2 = (k a^2 / 4) cosh kd (2 + cosh 2kd) / sinh^3 kd.
  const double a = 0.05, kd = 1.0, k = 2.0;
  const double stokes =
      k * a * a / 4 * std::cosh(kd) * (2 + std::cosh(2 * kd)) / std::pow(std::sinh(kd), 3);
  std::printf("Stokes bound second harmonic for H = 0.1 m: %.2f mm\n", 1000 * stokes);
  EXPECT_LT(free_amplitude[1], free_amplitude[0]);
}

}  // namespace
}  // namespace flumen
