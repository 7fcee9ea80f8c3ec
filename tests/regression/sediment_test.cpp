// The sediment phase (issue 16; docs/physics/sediment.md 8.4): the checks that must pass before
// flushing, each against its analytic statement: Bingham plug flow between plates, a
// submerged bed at rest (displacement, erosion, hydrostatic pressure with the mixture's
// density, mass), dry slopes against the angle of repose, and the flushing scene's mass
// and where it scours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "simulation_support.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

constexpr double kG = 9.81;

// The regression tests' faster scheme (test_support.hpp): velocity Verlet with the
// predicted rates at the scene's own CFL, one rate evaluation a step against the shipped
// symplectic scheme's two, at the same time step. Measured against the shipped scheme
// (2026-12-25, one thread each): the column collapse's runouts +3.8, +0.7 and +4.7 % (a =
// 0.5, 1, 2; fit 1.233 a^0.985 against 1.196 a^0.979), within the collapse's dependence on
// the step (docs/validation/sediment.md), in 128 s (279 s in the last CI); the slopes'
// faces within 0.6 deg (the dry 40 deg slope ends at 28.9 against 28.4 deg, the others
// within 0.01 deg); the Bingham plug's speed and width the same (+1.36 %, -0.77 %). Not for
// the flushing scene: its erosion switch acts once a rate evaluation, and with one a step
// 1 500 particles were eroded in 3 s against 1 938 (-23 %).
nlohmann::json faster(nlohmann::json json) {
  return test::with_predicted_velocity_verlet(json);
}

// The last row of a probe file, by column name.
std::map<std::string, double> last_row(const std::string& path) {
  std::ifstream in(path);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::map<std::string, double> row;
  std::stringstream h(header), v(last);
  for (std::string name, cell; std::getline(h, name, ',') && std::getline(v, cell, ',');)
    row[name] = std::stod(cell);
  return row;
}

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= x.size(), my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
  return sxy / sxx;
}

// Plane Bingham flow between plates y = 0 and L under a body force F (the shipped
// bingham2d.json): with half-width H = L/2 and s = |y - H|, the plug s <= y_p =
// tau_y/(rho F) moves at u_p = F (H - y_p)^2/(2 nu), and outside it
// u = [F (H^2 - s^2)/2 - F y_p (H - s)]/nu (docs/physics/sediment.md 8.4, check 3).
// From the steady profile (the mean speed of each row of particles): the plug's speed
// (the rows with s < y_p/2) within 3 % of u_p, and the plug's half-width, the y_p whose
// exact profile fits the rows best (least squares; with rows dp apart the width cannot be
// read off the profile itself), within 3 % of y_p (issue 16). The bi-viscous model (mu_max
// = 100 mu below the yield stress) has a plug 1 % wider than the ideal one creeping at 1 %
// of u_p, so a converged run reads about +1 % and +1 %. With the plastic stress by its
// divergence (the scene's viscous_form), h = 2 dp: measured +1.45 % and -0.8 % here (L/16),
// +1.2 % and -0.5 % at L/24 (docs/validation/sediment.md); with the Morris term and the
// harmonic mean the same scene gave -2.4 % and +3.9 %, and +6 % speed at L/24.
TEST(Sediment, BinghamPlugFlowMatchesTheAnalyticPlugWidthAndSpeed) {
  auto json = faster(test::shipped_scene("bingham2d.json"));
  json["output"]["frame_interval"] = 0;
  const test::TempDir dir;
  const test::RunStates run = test::run_scene(json, dir);
  const double L = 1e-3, H = L / 2, F = 2e-4, nu = 1e-6, rho = 1500;
  const double tau = json["components"][1]["cohesion"];
  const double yp = tau / (rho * F);
  auto exact = [&](double s, double plug) {
    return s <= plug ? F * (H - plug) * (H - plug) / (2 * nu)
                     : (F * (H * H - s * s) / 2 - F * plug * (H - s)) / nu;
  };
  const double up = exact(0, yp);
  const double dp = json["discretisation"]["spacing"];
  std::map<long, std::pair<double, int>> rows;  // row index -> (sum of u, count)
  for (std::size_t i = 0; i < run.end.id.size(); ++i) {
    if (run.end.kind[i] != kFluid) continue;
    auto& r = rows[std::lround(run.end.position[i][1] / dp - 0.5)];
    r.first += run.end.velocity[i][0], ++r.second;
  }
  std::vector<double> s, u;
  for (const auto& [k, r] : rows)
    s.push_back(std::abs((k + 0.5) * dp - H)), u.push_back(r.first / r.second);
  double plug = 0;
  int n_plug = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k] < yp / 2) plug += u[k], ++n_plug;
  plug /= n_plug;
  EXPECT_NEAR(plug, up, 0.03 * up) << "plug speed " << plug << " m/s, analytic " << up;
  double width = 0, best = INFINITY;
  for (int k = 0; k <= 4000; ++k) {  // y_p from 0.5 to 1.5 times the analytic, by 0.025 %
    const double trial = yp * (0.5 + k / 4000.0);
    double sum = 0;
    for (std::size_t q = 0; q < s.size(); ++q) sum += std::pow(u[q] - exact(s[q], trial), 2);
    if (sum < best) best = sum, width = trial;
  }
  std::printf("Bingham plug: speed %+.2f %%, half-width %+.2f %% of the analytic\n",
              100 * (plug / up - 1), 100 * (width / yp - 1));
  EXPECT_NEAR(width, yp, 0.03 * yp) << "plug half-width " << width << " m, analytic " << yp;
}

// A submerged bed at rest (the shipped sediment_bed2d.json, 20 s; check 1 of 8.4 in
// docs/physics/sediment.md), with "release": "yield", under which a fixed particle is freed when it
// would slide or yields (with the default, erosion, only erosion could move it): every
// sediment particle stays within dp/2 of where it started, none is
// eroded, the pressure below the bed surface grows with the mixture's density (the slope
// of p against z over the bed's interior within 5 % of rho_m g; water's is 43 % less),
// and the sediment's mass is that of the start, exactly.
TEST(Sediment, SubmergedBedStaysAtRestWithAHydrostaticMixturePressure) {
  auto json = faster(test::shipped_scene("sediment_bed2d.json"));
  json["output"]["frame_interval"] = 0;
  json["components"][1]["release"] = "yield";
  const test::TempDir dir;
  const test::RunStates run = test::run_scene(json, dir);
  const double dp = json["discretisation"]["spacing"];
  const double rho_m = json["geometry"][0]["density"];
  std::map<std::uint64_t, std::array<double, 3>> start;
  double mass0 = 0;
  for (std::size_t i = 0; i < run.start.id.size(); ++i)
    if (run.start.kind[i] == kFluid && run.start.mass[i] > 1.2 * 1000 * dp * dp) {
      start[run.start.id[i]] = run.start.position[i];
      mass0 += run.start.mass[i];
    }
  ASSERT_EQ(start.size(), 80u);
  double largest = 0, mass = 0;
  std::vector<double> z, p;
  for (std::size_t i = 0; i < run.end.id.size(); ++i) {
    const auto it = start.find(run.end.id[i]);
    if (it == start.end()) continue;
    mass += run.end.mass[i];
    const auto& x0 = it->second;
    const auto& x = run.end.position[i];
    largest = std::max(largest, std::hypot(x[0] - x0[0], x[1] - x0[1]));
    if (x[0] > 0.1 && x[0] < 0.4) z.push_back(x[1]), p.push_back(run.end.pressure[i]);
  }
  EXPECT_LT(largest, 0.5 * dp) << "largest sediment displacement " << largest / dp << " dp";
  EXPECT_EQ(mass, mass0) << "the sediment's mass changed";
  const double gradient = -slope(z, p);
  EXPECT_NEAR(gradient, rho_m * kG, 0.05 * rho_m * kG)
      << "dp/dz in the bed " << gradient << " Pa/m, mixture " << rho_m * kG << ", water "
      << 1000 * kG;
  const auto row = last_row(dir.file("out/probes/sediment.csv"));
  EXPECT_EQ(row.at("eroded"), 0) << "grains eroded under still water";
  EXPECT_NEAR(row.at("fixed_mass") + row.at("mobile_mass"), mass0, 1e-12 * mass0);
  EXPECT_NEAR(row.at("flushed_mass"), 0, 1e-12 * mass0);
}

// The summary figures of sediment.mohr_coulomb of the run written into `dir`.
nlohmann::json sediment_figures(const test::TempDir& dir) {
  return test::read_json(dir.file("out") +
                         "/summary.json")["component_figures"]["sediment.mohr_coulomb"];
}

// The angle of a granular slope at the end of a run (degrees): a line fitted to the top of
// the sediment in each column of width dp, over the columns between 20 and 80 % of the way
// from the sediment's base (its lowest particle's bottom) to the highest top.
double slope_angle(const ParticleSnapshot& p, double dp, double rest_density) {
  std::map<long, double> top;
  double base = INFINITY;
  for (std::size_t i = 0; i < p.id.size(); ++i)
    if (p.kind[i] == kFluid && p.mass[i] > 0.5 * (1000 + rest_density) * dp * dp) {
      const long c = std::lround(std::floor(p.position[i][0] / dp));
      top[c] = top.count(c) ? std::max(top[c], p.position[i][1]) : p.position[i][1];
      base = std::min(base, p.position[i][1] - dp / 2);
    }
  double highest = -INFINITY;
  for (const auto& [c, z] : top) highest = std::max(highest, z + dp / 2);
  std::vector<double> x, z;
  for (const auto& [c, zc] : top) {
    const double f = (zc + dp / 2 - base) / (highest - base);
    if (f > 0.2 && f < 0.8) x.push_back((c + 0.5) * dp), z.push_back(zc + dp / 2);
  }
  return std::atan(-slope(x, z)) * 180 / 3.141592653589793;
}

// A granular slope scene (phi = 30 deg, a wedge 0.2 m high against the left wall, its face at
// phi + 10 = 40 deg) slumps to phi within 3 deg by the scene's end. The face as built is
// within `built` deg of 40 (the lattice's staircase).
void expect_steeper_slope_slumps_to_phi(nlohmann::json json, double built) {
  json["output"]["frame_interval"] = 0;
  const double dp = json["discretisation"]["spacing"];
  const double rho_m = json["geometry"][0]["density"];
  const test::TempDir dir;
  const test::RunStates run = test::run_scene(json, dir);
  EXPECT_NEAR(slope_angle(run.start, dp, rho_m), 40, built) << "the slope as built";
  const double angle = slope_angle(run.end, dp, rho_m);
  EXPECT_NEAR(angle, 30, 3) << "the 40 deg slope ended at " << angle << " deg";
  // The component's own figure of the face (summary.json) is the same line.
  const auto figures = sediment_figures(dir);
  EXPECT_NEAR(figures["face_angle_deg"].get<double>(), angle, 0.1);
  EXPECT_NEAR(figures["repose_error_deg"].get<double>(), std::abs(angle - 30), 0.1);
}

// The same scene with its face at phi - 5 = 25 deg stays: every sediment particle within
// dp/2 of its start and the fitted angle within `resolved` deg of the one as built (the
// fit's resolution: a grain that crosses a column's edge moves that column's top by dp), the
// face as built within `built` deg of 25. With `water` the still water over the wedge is
// the scene's second polygon, its corner on the wedge's toe moved with it.
void expect_gentler_slope_stays(nlohmann::json json, bool water, double built, double resolved) {
  json["output"]["frame_interval"] = 0;
  const double dp = json["discretisation"]["spacing"];
  const double rho_m = json["geometry"][0]["density"];
  const double toe = 0.2 / std::tan(25 * 3.141592653589793 / 180);
  json["geometry"][0]["points"] = {0, 0, toe, 0, 0, 0.2};
  if (water) json["geometry"][1]["points"][2] = toe;
  const test::TempDir dir;
  const test::RunStates run = test::run_scene(json, dir);
  const double angle0 = slope_angle(run.start, dp, rho_m), angle = slope_angle(run.end, dp, rho_m);
  EXPECT_NEAR(angle0, 25, built) << "the slope as built";
  EXPECT_NEAR(angle, angle0, resolved) << "the 25 deg slope moved to " << angle << " deg";
  std::map<std::uint64_t, std::array<double, 3>> start;
  for (std::size_t i = 0; i < run.start.id.size(); ++i)
    if (run.start.mass[i] > 0.5 * (1000 + rho_m) * dp * dp)
      start[run.start.id[i]] = run.start.position[i];
  double largest = 0;
  for (std::size_t i = 0; i < run.end.id.size(); ++i) {
    const auto it = start.find(run.end.id[i]);
    if (it == start.end()) continue;
    const auto& x0 = it->second;
    largest = std::max(largest,
                       std::hypot(run.end.position[i][0] - x0[0], run.end.position[i][1] - x0[1]));
  }
  EXPECT_LT(largest, 0.5 * dp) << "largest sediment displacement " << largest / dp << " dp";
}

// Dry granular slopes (the shipped sediment_slope2d.json, 3 s, dp = 0.01 m = H/20;
// docs/physics/sediment.md 8.4, check 2): the faces as built within 1.5 deg, the fit over
// the 10-14 columns of its window resolves 0.5 deg.
TEST(Sediment, DrySlopeSteeperThanPhiSlumpsToPhi) {
  expect_steeper_slope_slumps_to_phi(faster(test::shipped_scene("sediment_slope2d.json")), 1.5);
}
TEST(Sediment, DrySlopeGentlerThanPhiStays) {
  expect_gentler_slope_stays(faster(test::shipped_scene("sediment_slope2d.json")), false, 1.5, 0.5);
}

// The same with "repose_surface": "fixed_bed" (experimental): the slope rule reads the fixed
// bed's surface under the mobile grains resting on it, which then no longer shelter it. The
// face ends within 3 deg of phi (measured 31.6 deg with this scheme; 28.9 at H/20 with the
// default surface; at H/40 29.6 against 33.3: docs/validation/sediment.md), and the 25 deg
// face, with no mobile grain on it, stays as with the default.
nlohmann::json with_fixed_bed_repose(nlohmann::json json) {
  json["components"][1]["repose_surface"] = "fixed_bed";
  return json;
}
TEST(Sediment, DrySlopeSlumpsToPhiWithTheFixedBedReposeSurface) {
  const auto json = with_fixed_bed_repose(faster(test::shipped_scene("sediment_slope2d.json")));
  expect_steeper_slope_slumps_to_phi(json, 1.5);
  expect_gentler_slope_stays(json, false, 1.5, 0.5);
}

// Submerged granular slopes (the shipped sediment_slope_submerged2d.json, 10 s under 0.3 m of
// still water, the pore pressure hydrostatic; check 2), at dp = 0.02 m (H/10) with the
// scene's own mu_max (the default h rho_w c0/8): the one resolution a CI run affords (the
// scene's H/20 takes 4.5-6.5 min a run; it ends at 32.8 deg: docs/validation/sediment.md).
// On the coarse lattice the faces as built are within 2.5 deg and the fit over the 5-7
// columns of its window resolves 1.5 deg (measured: 40 deg as built 38.2, ended 30.4; 25 deg
// as built 24.0, ended 25.0).
nlohmann::json submerged_slope_at_h10() {
  auto json = faster(test::shipped_scene("sediment_slope_submerged2d.json"));
  json["discretisation"]["spacing"] = 0.02;
  return json;
}
TEST(Sediment, SubmergedSlopeSteeperThanPhiSlumpsToPhi) {
  expect_steeper_slope_slumps_to_phi(submerged_slope_at_h10(), 2.5);
}
TEST(Sediment, SubmergedSlopeGentlerThanPhiStays) {
  expect_gentler_slope_stays(submerged_slope_at_h10(), true, 2.5, 1.5);
}

// Granular column collapse (the shipped column_collapse2d.json; docs/physics/sediment.md 8.4,
// check 4): dry columns of one height H0 = 0.2 m and lengths L0 = 0.4, 0.2, 0.1 m (aspect
// ratios a = H0/L0 = 0.5, 1, 2) collapse and stop within about 0.8 s (the scene runs
// 1.5 s, the test 1 s: the fronts at 1 s are those at 1.5 s and at 6 s within 1 mm,
// docs/validation/sediment.md). The normalised runout (L_inf - L0)/L0
// against a, fitted as c a^n over the three, has n within 0.8-1.1 (Balmforth & Kerswell
// 2005: n = 0.9 +- 0.1 in wide channels) and c within 20 % of the 1.2 of Lube et al. 2005
// (quasi-2D, a below 2-3; the constant is material dependent: Balmforth & Kerswell). L_inf
// is the deposit's front, the farthest sediment particle's x + dp/2. The column with
// a = 0.5 keeps its height within dp (the failure does not reach the top: Lube et al.
// 2005; their a = 1 keeps it too, here 0.84 H0: docs/validation/sediment.md).
TEST(Sediment, ColumnCollapseRunoutGrowsAboutLinearlyWithTheAspectRatio) {
  auto json = faster(test::shipped_scene("column_collapse2d.json"));
  json["output"]["frame_interval"] = 0;
  json["run"]["end_time"] = 1.0;
  const double dp = json["discretisation"]["spacing"];
  const double height = json["geometry"][0]["max"][1];
  std::vector<double> log_a, log_runout;
  for (const double length : {0.4, 0.2, 0.1}) {
    json["geometry"][0]["max"][0] = length;
    const test::TempDir dir;
    const test::RunStates run = test::run_scene(json, dir);
    double front = 0, top = 0;
    for (std::size_t i = 0; i < run.end.id.size(); ++i)
      if (run.end.kind[i] == kFluid) {
        front = std::max(front, run.end.position[i][0] + dp / 2);
        top = std::max(top, run.end.position[i][1] + dp / 2);
      }
    EXPECT_NEAR(sediment_figures(dir)["front"].get<double>(), front, 0.01 * dp)
        << "the component's figure of the front";
    const double a = height / length, runout = (front - length) / length;
    std::cout << "a = " << a << ": (L_inf - L0)/L0 = " << runout << ", H_inf/H0 = " << top / height
              << "\n";
    ASSERT_GT(runout, 0) << "a = " << a << ": the column did not spread";
    if (a <= 0.5) {
      EXPECT_NEAR(top, height, dp) << "a = " << a << ": the column's top fell";
    }
    log_a.push_back(std::log(a));
    log_runout.push_back(std::log(runout));
  }
  const double n = slope(log_a, log_runout);
  // The fit's constant: the mean of log(runout) - n log(a) over the three.
  double log_c = 0;
  for (std::size_t k = 0; k < log_a.size(); ++k)
    log_c += (log_runout[k] - n * log_a[k]) / double(log_a.size());
  std::cout << "fitted (L_inf - L0)/L0 = " << std::exp(log_c) << " a^" << n << "\n";
  EXPECT_GE(n, 0.8) << "runout exponent " << n;
  EXPECT_LE(n, 1.1) << "runout exponent " << n;
  EXPECT_NEAR(std::exp(log_c), 1.2, 0.2 * 1.2) << "runout constant";
}

// The top of the fixed bed over x in [x0, x1] in a frame written with the field
// sediment.regime (2: fixed): the highest fixed particle's z plus dp/2.
double fixed_bed_height(const std::string& frame, double x0, double x1, double dp) {
  std::vector<double> position, regime;
  for (const auto& a : test::frame_arrays(test::read_text(frame))) {
    auto& out = a.name == "position" ? position : regime;
    if (a.name != "position" && a.name != "sediment.regime") continue;
    out.resize(a.bytes.size() / sizeof(double));
    std::memcpy(out.data(), a.bytes.data(), out.size() * sizeof(double));
  }
  double top = -INFINITY;
  for (std::size_t i = 0; i < regime.size(); ++i)
    if (regime[i] == 2 && position[3 * i] > x0 && position[3 * i] < x1)
      top = std::max(top, position[3 * i + 1] + dp / 2);
  return top;
}

// The flushing scene (the shipped flushing2d.json, its first 3 s; docs/physics/sediment.md 8.4,
// check 5 and the flushing case): the sediment's mass is conserved exactly, fixed plus
// mobile plus flushed, the flushed part counted by the core's outflow (its removed mass
// less the water's); the outflow erodes the bed at the outlet (the scour cone starts:
// the fixed bed over the conduit's first 0.3 m falls by at least dp), and where the
// water is slow, within 0.5 m of the upstream wall, the bed does not move (every sediment
// particle there within dp/2 of its start; farther downstream the surface layer is
// eroded from 2 s on, docs/validation/sediment.md).
TEST(Sediment, FlushingConservesTheSedimentAndScoursOnlyWhereTheFlowErodes) {
  auto json = test::shipped_scene("flushing2d.json");
  json["run"]["end_time"] = 3.0;
  json["output"]["frame_interval"] = 3.0;
  json["output"]["fields"] = {"sediment.regime"};
  const test::TempDir dir;
  const test::RunStates run = test::run_scene(json, dir);
  const double dp = json["discretisation"]["spacing"];
  const double rho_m = json["geometry"][0]["density"];
  auto sediment = [&](double m) { return m > 0.5 * (1000 + rho_m) * dp * dp; };
  double sediment0 = 0, water0 = 0, sediment1 = 0, water1 = 0;
  std::map<std::uint64_t, std::array<double, 3>> start;

  for (std::size_t i = 0; i < run.start.id.size(); ++i) {
    if (run.start.kind[i] != kFluid) continue;
    (sediment(run.start.mass[i]) ? sediment0 : water0) += run.start.mass[i];
    if (sediment(run.start.mass[i]) && run.start.position[i][0] < 0.5)
      start[run.start.id[i]] = run.start.position[i];
  }
  double largest = 0;
  for (std::size_t i = 0; i < run.end.id.size(); ++i) {
    if (run.end.kind[i] != kFluid) continue;
    (sediment(run.end.mass[i]) ? sediment1 : water1) += run.end.mass[i];
    const auto it = start.find(run.end.id[i]);
    if (it != start.end())
      largest = std::max(largest, std::hypot(run.end.position[i][0] - it->second[0],
                                             run.end.position[i][1] - it->second[1]));
  }
  const double flushed = run.summary.outflow_mass - (water0 - water1);
  EXPECT_GT(flushed, 0) << "no sediment left through the outlet in 3 s";
  EXPECT_NEAR(sediment1 + flushed, sediment0, 1e-9 * sediment0)
      << "sediment in the domain " << sediment1 << " kg/m + flushed " << flushed << ", at t = 0 "
      << sediment0;
  const auto row = last_row(dir.file("out/probes/sediment.csv"));
  EXPECT_NEAR(row.at("fixed_mass") + row.at("mobile_mass"), sediment1, 1e-9 * sediment0);
  EXPECT_LT(largest, 0.5 * dp) << "the bed moved upstream, where the water is slow";
  const double bed0 = fixed_bed_height(dir.file("out/frames/frame_000000.vtp"), 2.9, 3.2, dp);
  const double bed1 = fixed_bed_height(dir.file("out/frames/frame_000001.vtp"), 2.9, 3.2, dp);
  std::printf(
      "flushing, 3 s: %.4f kg/m of sediment flushed, fixed bed at the outlet %.4f -> %.4f m, "
      "largest displacement within 0.5 m of the upstream wall %.3f dp\n",
      flushed, bed0, bed1, largest / dp);
  EXPECT_LT(bed1, bed0 - dp) << "no scour at the outlet: the fixed bed there went from " << bed0
                             << " to " << bed1 << " m";
}

}  // namespace
}  // namespace flumen
