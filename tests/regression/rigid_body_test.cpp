// Rigid bodies (issue 15, seed slide 49; docs/physics/coupling.md 7.4): Archimedes, free heave
// decay, roll stability, a sinking body at rest on the bed, momentum exchange and a floating cube
// in 3D, each against its analytic statement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>

#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

constexpr double kRho = 1000, kG = 9.81, kPi = std::numbers::pi;

// A probe file as columns by name.
struct Table {
  std::map<std::string, std::vector<double>> column;
  const std::vector<double>& operator[](const std::string& name) const { return column.at(name); }
  std::size_t rows() const { return column.empty() ? 0 : column.begin()->second.size(); }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  Table t;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (const auto& name : names) {
      std::getline(row, cell, ',');
      t.column[name].push_back(std::stod(cell));
    }
  }
  return t;
}

// The mean of column `name` over t in [t0, t1].
double mean(const Table& t, const std::string& name, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t["t"][i] >= t0 && t["t"][i] <= t1) sum += t[name][i], ++n;
  return n ? sum / n : NAN;
}

// Runs the scene; returns the folder of its output (kept by `dir`).
void run_scene(const nlohmann::json& json, const test::TempDir& dir) {
  test::write_text(dir.file("scene.json"), json.dump(2));
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(dir.file("scene.json")), catalog);
  RunOptions o;
  o.out_dir = dir.file("out");
  o.progress = false;
  sim->run(o);
}

// The regression tests' faster scheme (one rate evaluation a step, test_support.hpp) at
// the scenes' CFL of 0.2: the body is advanced with its kicks and drifts as with the
// shipped symplectic scheme.
nlohmann::json faster(nlohmann::json json) {
  return test::with_predicted_velocity_verlet(json);
}

Table body_probe(const test::TempDir& dir, const std::string& object = "box") {
  return read_table(dir.file("out/probes/body_" + object + ".csv"));
}

// Archimedes (docs/physics/coupling.md 7.4): the shipped box, B = 0.4 m, density 500, starts at its
// draft D = M/(rho0 B) = 0.1 m; over the last second its mean draft is within 2 % of D
// and the fluid's vertical force within 1 % of its weight.
TEST(RigidBody, BoxOfHalfTheWaterDensityFloatsAtItsArchimedesDraft) {
  auto json = faster(test::shipped_scene("floating_box2d.json"));
  json["probes"] = nlohmann::json::array();
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  const double B = 0.4, H = 0.2, M = 500 * B * H, D = M / (kRho * B), surface = 0.5;
  const double t1 = json["run"]["end_time"], t0 = t1 - 1;
  const double draft = surface - (mean(b, "y", t0, t1) - H / 2);
  EXPECT_NEAR(draft, D, 0.02 * D) << "draft " << draft << " m, Archimedes " << D << " m";
  const double fy = mean(b, "fy", t0, t1);
  EXPECT_NEAR(fy, M * kG, 0.01 * M * kG) << "fluid force " << fy << " N/m, weight " << M * kG;
  EXPECT_NEAR(mean(b, "x", t0, t1), 1.0, 0.01) << "the box drifted sideways";
}

// The shipped box with ghost walls and with semi-analytic walls in place of the dummy
// particles (docs/physics/coupling.md 7.1): ghost walls give the body the reaction of their
// ghost forces, semi-analytic walls the Shepard wall pressure over the body's elements. Its
// mean draft over the second second within 2 % of Archimedes', the fluid force within 1 %
// of the weight, no sideways drift (measured: ghost +0.04 %, -0.02 %; semi-analytic
// -0.35 %, +0.04 %; the third second as with dummy walls: +0.62 % and +0.36 %).
nlohmann::json with_walls(nlohmann::json json, const std::string& walls) {
  if (walls == "boundary.ghost") {
    json["components"][1] = {{"type", walls}, {"alpha", 0.02}};
  } else {
    json["components"][1] = {{"type", walls}};
    json["discretisation"]["smoothing_ratio"] = 2;  // as the semi-analytic dam breaks
  }
  return json;
}

TEST(RigidBody, BoxFloatsAtItsArchimedesDraftWithGhostAndSemiAnalyticWalls) {
  for (const char* walls : {"boundary.ghost", "boundary.semi_analytic"}) {
    SCOPED_TRACE(walls);
    auto json = with_walls(faster(test::shipped_scene("floating_box2d.json")), walls);
    json["probes"] = nlohmann::json::array();
    json["run"]["end_time"] = 2.0;
    const test::TempDir dir;
    run_scene(json, dir);
    const Table b = body_probe(dir);
    const double B = 0.4, H = 0.2, M = 500 * B * H, D = M / (kRho * B), surface = 0.5;
    const double draft = surface - (mean(b, "y", 1.0, 2.0) - H / 2);
    EXPECT_NEAR(draft, D, 0.02 * D) << "draft " << draft << " m, Archimedes " << D << " m";
    const double fy = mean(b, "fy", 1.0, 2.0);
    EXPECT_NEAR(fy, M * kG, 0.01 * M * kG) << "fluid force " << fy << " N/m, weight " << M * kG;
    EXPECT_NEAR(mean(b, "x", 1.0, 2.0), 1.0, 0.01) << "the box drifted sideways";
  }
}

// Free heave decay (docs/physics/coupling.md 7.4): the shipped decay flume, a box of
// B = 0.4 m, height 0.4 m, density 500 (draft D = 0.2 m) in heave only, released 0.1 D
// below its equilibrium (bottom at 0.28 m instead of 0.3 m) in a tank whose ends damp the
// waves it radiates. The box oscillates about its rest level z_eq (the
// mean over the last half second, within 2 % of D of Archimedes') with the period
// T_n = 2 pi sqrt((M + a33)/(rho0 g B)), a33 = C_A rho0 pi (B/2)^2 / 2 with C_A = 1.51 for
// the double body B x 2D, a square (DNV-RP-C205 table A-1): T_n = 1.33 s. The heave is
// strongly damped (the box radiates waves): after two periods it is within the tank's
// sloshing, so the period is taken from the first four turning points (the zero
// crossings of the heave velocity; for a damped oscillator they are half a period apart,
// as the zero crossings of z - z_eq are): within 15 % of T_n. Each swing, from one
// turning point to the next (the release at rest is the first), is shorter than the one
// before.
TEST(RigidBody, FreeHeaveDecayHasTheNaturalPeriodAndDecays) {
  auto json = faster(test::shipped_scene("heave_decay2d.json"));
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  const double B = 0.4, M = 500 * B * 0.4, D = M / (kRho * B);
  const double a33 = 0.5 * 1.51 * kRho * kPi * (B / 2) * (B / 2);
  const double Tn = 2 * kPi * std::sqrt((M + a33) / (kRho * kG * B));
  const double z_eq = mean(b, "y", 2.5, 3.0);
  EXPECT_NEAR(z_eq, 0.5 - D + 0.2, 0.02 * D) << "rest level against Archimedes";
  // Turning points: t = 0 (released at rest), then the zero crossings of the velocity.
  std::vector<double> turns = {0.0}, levels = {b["y"][0]};
  for (std::size_t i = 1; i < b.rows() && turns.size() < 5; ++i) {
    const double v0 = b["vy"][i - 1], v1 = b["vy"][i];
    if (b["t"][i - 1] <= 0 || (v0 < 0) == (v1 < 0)) continue;
    turns.push_back(b["t"][i - 1] + (b["t"][i] - b["t"][i - 1]) * v0 / (v0 - v1));
    levels.push_back(b["y"][i]);
  }
  ASSERT_EQ(turns.size(), 5u) << "fewer than four turning points after the release";
  const double period = 0.5 * ((turns[3] - turns[1]) + (turns[4] - turns[2]));
  EXPECT_NEAR(period, Tn, 0.15 * Tn) << "heave period " << period << " s, T_n " << Tn << " s";
  // Decaying: each swing (from one turning point to the next) shorter than the one before.
  for (std::size_t k = 2; k < levels.size(); ++k)
    EXPECT_LT(std::abs(levels[k] - levels[k - 1]), std::abs(levels[k - 1] - levels[k - 2]))
        << "swing " << k << " grew";
}

// Roll (docs/physics/coupling.md 7.4): GM = KB + BM - KG with BM = B^2/(12 D). The shipped box (B =
// 0.4, H = 0.2, D = 0.1: GM = 0.05 + 0.133 - 0.1 = +0.083 m) released at 10 degrees swings back
// through upright and settles about it; a tall narrow box (B = 0.2, H = 0.4, D = 0.2: GM = 0.1 +
// 0.017 - 0.2 = -0.083 m) released at 10 degrees capsizes onto its side.
void tilt_history(double beam, double height, double end_time, std::vector<double>& tilt,
                  std::vector<double>& t) {
  auto json = test::shipped_scene("floating_box2d.json");
  json["geometry"][2]["min"] = {1.0 - beam / 2, 0.5 - height / 2};
  json["geometry"][2]["max"] = {1.0 + beam / 2, 0.5 + height / 2};
  json["geometry"][2]["angle"] = 10;
  json["probes"] = nlohmann::json::array();
  json["run"]["end_time"] = end_time;
  json = faster(json);
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  for (std::size_t i = 0; i < b.rows(); ++i) {
    t.push_back(b["t"][i]);
    tilt.push_back(10 + b["angle"][i] * 180 / kPi);  // the probe's angle is from the build
  }
}

TEST(RigidBody, BoxWithPositiveMetacentricHeightRightsItself) {
  std::vector<double> tilt, t;
  tilt_history(0.4, 0.2, 2.5, tilt, t);
  double late = 0, first_min = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 1.0) first_min = std::min(first_min, tilt[i]);
    if (t[i] > 2.0) late = std::max(late, std::abs(tilt[i]));
  }
  EXPECT_LT(first_min, 0) << "the box did not swing back through upright";
  EXPECT_GT(first_min, -10) << "the first swing grew";
  EXPECT_LT(late, 3) << "after 2 s the box is not upright within 3 degrees";
}

TEST(RigidBody, TallBoxWithNegativeMetacentricHeightCapsizes) {
  std::vector<double> tilt, t;
  tilt_history(0.2, 0.4, 2.5, tilt, t);
  double late = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 2.0) late += std::abs(tilt[i]), ++n;
  late /= n;
  EXPECT_NEAR(late, 90, 15) << "after 2 s the tall box should lie on its side";
}

// A dense box sinks and rests on the bed (issue 15, point 2): the shipped sinking box
// (0.2 m x 0.1 m, density 2000), here at dp = 0.02 m (the shipped 0.01 m behaves the same:
// docs/validation/bodies.md), reaches the bed at about 0.75 s. From 1.5 s
// on, its lowest particle is never more than 0.1 dp deeper than half a spacing above the
// bed (its cell on the bed face), and its position changes by less than 0.1 dp.
TEST(RigidBody, SinkingBoxComesToRestOnTheBedWithoutPenetrating) {
  auto json = test::shipped_scene("sinking_box2d.json");
  json["discretisation"]["spacing"] = 0.02;
  json = faster(json);
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  const double dp = json["discretisation"]["spacing"], H = 0.1;
  double lo_y = INFINITY, hi_y = -INFINITY, lo_x = INFINITY, hi_x = -INFINITY;
  for (std::size_t i = 0; i < b.rows(); ++i) {
    if (b["t"][i] < 1.5) continue;
    lo_y = std::min(lo_y, b["y"][i]), hi_y = std::max(hi_y, b["y"][i]);
    lo_x = std::min(lo_x, b["x"][i]), hi_x = std::max(hi_x, b["x"][i]);
  }
  ASSERT_TRUE(std::isfinite(lo_y)) << "no probe rows after 1.5 s";
  // The lowest particle centre is at y - H/2 + dp/2; the bed face at 0.
  EXPECT_GT(lo_y - H / 2, -0.1 * dp) << "the box sank into the bed";
  EXPECT_LT(hi_y - H / 2, 0.1 * dp) << "the box is not on the bed";
  EXPECT_LT(hi_y - lo_y, 0.1 * dp) << "vertical jitter at rest";
  EXPECT_LT(hi_x - lo_x, 0.1 * dp) << "the box slides on the bed";
}

// Momentum exchange (docs/physics/coupling.md 7.4): a body of the water's density moving through
// water at rest, in a domain periodic in x and y without gravity, so that no external force acts:
// the fluid's momentum plus M V stays what it was, to the probes' 10 digits; with dummy
// walls (the pair terms of fluid.wcsph) and with repulsive walls (their own wall force).
TEST(RigidBody, FluidAndBodyMomentumIsConserved) {
  // The third case adds fluid.wcsph's laminar term (nu = 1e-5 m^2/s, no-slip wall
  // particles): the body takes its reaction on the wall rows as it takes the others.
  for (const auto& [walls, nu] :
       {std::pair{"boundary.dummy", 0.0}, std::pair{"boundary.repulsive", 0.0},
        std::pair{"boundary.dummy", 1e-5}}) {
    SCOPED_TRACE(std::string(walls) + ", nu " + std::to_string(nu));
    nlohmann::json json = test::shipped_scene("floating_box2d.json");
    json["components"][1] = {{"type", walls}};
    if (nu > 0) json["components"][0]["nu"] = nu;
    if (std::string(walls) == "boundary.repulsive") json["components"][1]["strength"] = 0.5;
    json["fluid"]["gravity"] = {0, 0};
    json["fluid"]["expected_speed"] = 0.5;
    json["domain"] = {{"min", {0, 0}}, {"max", {1.0, 1.0}}, {"periodic", "xy"}};
    json["geometry"] = {{{"type", "fluid_box"},
                         {"name", "water"},
                         {"min", {0, 0}},
                         {"max", {1.0, 1.0}},
                         {"hydrostatic", false}},
                        {{"type", "wall_block"},
                         {"name", "box"},
                         {"min", {0.4, 0.4}},
                         {"max", {0.6, 0.6}},
                         {"displaces_fluid", true}}};
    json["components"][2] = {{"type", "body.rigid"},    {"object", "box"},
                             {"density", 1000},         {"velocity", {0.2, 0.1}},
                             {"angular_velocity", 1.0}, {"interval", 0.0}};
    json["probes"] = {
        {{"type", "probe.conservation"}, {"name", "conservation"}, {"interval", 0.0}}};
    json["run"]["end_time"] = 0.5;
    const test::TempDir dir;
    run_scene(json, dir);
    const Table b = body_probe(dir);
    const Table f = read_table(dir.file("out/probes/conservation.csv"));
    ASSERT_EQ(b.rows(), f.rows());
    const double M = 1000 * 0.2 * 0.2;
    const double px0 = f["px"][0] + M * b["vx"][0], py0 = f["py"][0] + M * b["vy"][0];
    double worst = 0, exchanged = 0;
    for (std::size_t i = 0; i < b.rows(); ++i) {
      worst = std::max({worst, std::abs(f["px"][i] + M * b["vx"][i] - px0),
                        std::abs(f["py"][i] + M * b["vy"][i] - py0)});
      exchanged = std::max(exchanged, std::abs(M * (b["vx"][i] - b["vx"][0])));
    }
    EXPECT_GT(exchanged, 0.1 * M * 0.2) << "the fluid barely slowed the body: no exchange to test";
    EXPECT_LT(worst, 1e-8 * M * 0.2) << "fluid + body momentum changed by " << worst << " kg m/s";
  }
}

// Momentum exchange with ghost walls: ghosts act on the fluid only, and the body takes
// the reaction of each ghost force, so fluid + body momentum is conserved wherever the fluid
// stays clear of the other walls. Ghost walls refuse periodic domains: a square of water
// without gravity, 0.2 m (2.5 supports) from the walls of a closed tank, with the moving
// body in it (it spreads by about 0.01 m). Measured: 2e-9 kg m/s (the probes'
// digits) of 4.5 exchanged.
TEST(RigidBody, FluidAndBodyMomentumIsConservedWithGhostWalls) {
  nlohmann::json json = with_walls(test::shipped_scene("floating_box2d.json"), "boundary.ghost");
  json["fluid"]["gravity"] = {0, 0};
  json["fluid"]["expected_speed"] = 0.5;
  json["domain"] = {{"min", {-0.2, -0.2}}, {"max", {1.4, 1.4}}};
  json["geometry"] = {
      {{"type", "fluid_box"},
       {"name", "water"},
       {"min", {0.2, 0.2}},
       {"max", {1.0, 1.0}},
       {"hydrostatic", false}},
      {{"type", "wall_box"}, {"name", "tank"}, {"min", {0, 0}}, {"max", {1.2, 1.2}}},
      {{"type", "wall_block"},
       {"name", "box"},
       {"min", {0.5, 0.5}},
       {"max", {0.7, 0.7}},
       {"displaces_fluid", true}}};
  json["components"][2] = {{"type", "body.rigid"},   {"object", "box"},         {"density", 1000},
                           {"velocity", {0.2, 0.1}}, {"angular_velocity", 1.0}, {"interval", 0.0}};
  json["probes"] = {{{"type", "probe.conservation"}, {"name", "conservation"}, {"interval", 0.0}}};
  json["run"]["end_time"] = 0.5;
  json = faster(json);
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  const Table f = read_table(dir.file("out/probes/conservation.csv"));
  ASSERT_EQ(b.rows(), f.rows());
  const double M = 1000 * 0.2 * 0.2, support = 2 * 1.5 * 0.02;
  double worst = 0, exchanged = 0, clearance = INFINITY;
  for (std::size_t i = 0; i < b.rows(); ++i) {
    worst = std::max({worst, std::abs(f["px"][i] + M * b["vx"][i] - f["px"][0] - M * b["vx"][0]),
                      std::abs(f["py"][i] + M * b["vy"][i] - f["py"][0] - M * b["vy"][0])});
    exchanged = std::max(exchanged, std::abs(M * (b["vx"][i] - b["vx"][0])));
    clearance = std::min(
        {clearance, f["min_x"][i], f["min_y"][i], 1.2 - f["max_x"][i], 1.2 - f["max_y"][i]});
  }
  ASSERT_GT(clearance, support) << "the water reached the tank's walls: their forces act";
  EXPECT_GT(exchanged, 0.1 * M * 0.2) << "the fluid barely slowed the body: no exchange to test";
  EXPECT_LT(worst, 1e-8 * M * 0.2) << "fluid + body momentum changed by " << worst << " kg m/s";
}

// 3D, six degrees of freedom (docs/physics/coupling.md 7.4): the shipped cube (a = 0.24 m, density
// 500, a/dp = 6) floats at its draft D = a/2 within 2 % from 0.75 s to 1.5 s, with the
// fluid force within 1 % of its weight (measured 2026-12-22: -1.32 %, +0.03 %; over the
// second second of a 2 s run -1.41 %, -0.03 %); upright it has GM = a/4 + a/6 - a/2 = -a/12 < 0,
// so released 10 degrees tilted about y it turns further, to swing about its stable
// position with an edge down (45 degrees: the mean tilt from 0.75 s to 1.5 s within 10
// degrees of it), without capsizing.
TEST(RigidBody, FloatingCubeHasItsArchimedesDraftAndTurnsAsItsMetacentricHeightSays) {
  const double a = 0.24, M = 500 * a * a * a, D = M / (kRho * a * a), surface = 0.4;
  {
    auto json = faster(test::shipped_scene("floating_cube3d.json"));
    json["run"]["end_time"] = 1.5;
    const test::TempDir dir;
    run_scene(json, dir);
    const Table b = body_probe(dir, "cube");
    const double draft = surface - (mean(b, "z", 0.75, 1.5) - a / 2);
    EXPECT_NEAR(draft, D, 0.02 * D) << "draft " << draft << " m, Archimedes " << D << " m";
    const double fz = mean(b, "fz", 0.75, 1.5);
    EXPECT_NEAR(fz, M * kG, 0.01 * M * kG) << "fluid force " << fz << " N, weight " << M * kG;
  }
  {
    auto json = faster(test::shipped_scene("floating_cube3d.json"));
    json["geometry"][2]["angle"] = 10;
    json["run"]["end_time"] = 1.5;
    const test::TempDir dir;
    run_scene(json, dir);
    const Table b = body_probe(dir, "cube");
    double largest = 0, sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < b.rows(); ++i) {
      const double tilt = 10 + b["pitch"][i] * 180 / kPi;
      largest = std::max(largest, std::abs(tilt));
      if (b["t"][i] >= 0.75) sum += tilt, ++n;
    }
    EXPECT_LT(largest, 80) << "the cube capsized";
    EXPECT_NEAR(sum / n, 45, 10) << "the cube does not swing about its edge-down position";
  }
}

// Free flight, before the body meets the water (docs/physics/coupling.md 7.2): released
// 0.2 m above the surface, the box falls as y0 - g t^2/2 (both integrators step a constant
// acceleration exactly, to round-off) and does not turn.
TEST(RigidBody, FallsFreelyAboveTheWater) {
  for (const char* integrator : {"integrator.symplectic", "integrator.velocity_verlet"}) {
    SCOPED_TRACE(integrator);
    auto json = test::shipped_scene("floating_box2d.json");
    json["geometry"][2]["min"] = {0.8, 0.7};
    json["geometry"][2]["max"] = {1.2, 0.9};
    json["integrator"] = {{"type", integrator}, {"cfl", 0.2}};
    json["components"][2]["interval"] = 0.0;
    json["probes"] = nlohmann::json::array();
    json["run"]["end_time"] = 0.1;
    const test::TempDir dir;
    run_scene(json, dir);
    const Table b = body_probe(dir);
    ASSERT_GT(b.rows(), 100u);
    for (std::size_t i = 0; i < b.rows(); ++i) {
      const double t = b["t"][i];
      ASSERT_NEAR(b["y"][i], 0.8 - 0.5 * kG * t * t, 1e-9) << "t = " << t;
      ASSERT_NEAR(b["vy"][i], -kG * t, 1e-9) << "t = " << t;
      ASSERT_EQ(b["angle"][i], 0) << "t = " << t;
      ASSERT_EQ(b["fy"][i], 0) << "the fluid touched the box at t = " << t;
    }
  }
}

// Torque-free rotation in 3D (Euler's equations, docs/physics/coupling.md 7.2): a block
// of 0.2 x 0.12 x 0.08 m (three different moments) spinning above the water keeps its
// angular momentum L = R I_b R^T w in world axes and its kinetic energy w . L / 2, to
// the integrator's second order (here within 1e-4 over 0.1 s, about 300 steps), while w
// itself turns (the gyroscopic term is at work). With the symplectic scheme: velocity
// Verlet evaluates the rates at w^(n+1/2), as it does the fluid's viscous terms at
// u^(n+1/2), which makes the gyroscopic term first order in dt.
TEST(RigidBody, SpinningBlockKeepsItsAngularMomentumAndEnergy) {
  auto json = test::shipped_scene("floating_cube3d.json");
  json["geometry"][2]["min"] = {0.3, 0.34, 0.6};
  json["geometry"][2]["max"] = {0.5, 0.46, 0.68};
  json["geometry"][1]["max"] = {0.8, 0.8, 0.8};
  json["discretisation"]["spacing"] = 0.02;
  json["geometry"][0]["max"] = {0.8, 0.8, 0.2};
  json["components"][2]["angular_velocity"] = {3.0, 5.0, 7.0};
  json["components"][2]["interval"] = 0.0;
  json["fluid"]["gravity"] = {0, 0, 0};
  json["fluid"]["expected_speed"] = 1.0;
  json["run"]["end_time"] = 0.1;  // the shipped symplectic scheme: see below
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir, "cube");
  // Inertia of the block of 10 x 6 x 4 cells, each with its own dp^2/6 (as the body's).
  const double dp = 0.02, M = 500 * 0.2 * 0.12 * 0.08;
  const Eigen::Vector3d n(10, 6, 4);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a) {
    // sum over the lattice of r_b^2 + r_c^2 per cell: M (n^2 - 1) dp^2 / 12 per axis
    const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
    I(a, a) = M * ((n[b1] * n[b1] - 1) + (n[b2] * n[b2] - 1)) * dp * dp / 12 + M * dp * dp / 6;
  }
  double L0 = 0, E0 = 0, worst_L = 0, worst_E = 0, turn = 0;
  Eigen::Vector3d L_start = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < b.rows(); ++i) {
    const Eigen::Quaterniond q(b["qw"][i], b["qx"][i], b["qy"][i], b["qz"][i]);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d w(b["wx"][i], b["wy"][i], b["wz"][i]);
    const Eigen::Vector3d L = R * I * R.transpose() * w;
    const double E = 0.5 * w.dot(L);
    if (i == 0) L_start = L, L0 = L.norm(), E0 = E;
    worst_L = std::max(worst_L, (L - L_start).norm() / L0);
    worst_E = std::max(worst_E, std::abs(E - E0) / E0);
    turn =
        std::max(turn, std::acos(std::clamp(
                           w.normalized().dot(Eigen::Vector3d(3, 5, 7).normalized()), -1.0, 1.0)));
  }
  EXPECT_LT(worst_L, 1e-4) << "angular momentum drift";
  EXPECT_LT(worst_E, 1e-4) << "kinetic energy drift";
  EXPECT_GT(turn, 0.05) << "w kept its direction: the gyroscopic term did nothing";
}

// The seed's case (slide 49): the box of the shipped flume scene, in heave, in regular
// long waves (kd = 0.5, T = 2.951 s, wavelength 6.28 m = 16 B) made by the piston: it
// follows the surface, its heave amplitude (first harmonic over 4 periods once the whole
// train has reached it, t0 = T_r + x/c_g + 2T, as the wave gauges do) within 10 % of the
// wave amplitude H/2. At d/dp = 10 here (B/dp = 8, D/dp = 2) in a flume 10 m long; the
// response curve over six periods is in docs/validation/bodies.md.
TEST(RigidBody, BoxInLongWavesFollowsTheSurface) {
  auto json = test::shipped_scene("floating_box_waves2d.json");
  const double T = json["components"][3]["period"], H = json["components"][3]["wave_height"];
  const double omega = 2 * kPi / T, depth = 0.5;
  double k = omega * omega / kG;
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * depth);
    k -= (kG * k * t - omega * omega) / (kG * t + kG * k * depth * (1 - t * t));
  }
  ASSERT_GE(2 * kPi / k, 10 * 0.4) << "not a long wave for the box";
  const double cg = omega / (2 * k) * (1 + 2 * k * depth / std::sinh(2 * k * depth));
  const double t0 = 2 * T + 3.0 / cg + 2 * T, t1 = t0 + 4 * T;
  json["discretisation"]["spacing"] = 0.05;
  // The flume 10 m long, its damping zone over the last 5 m (as the wave-flume tests).
  json["geometry"][0]["max"][0] = 10.0;
  json["geometry"][1]["max"][0] = 10.0;
  json["domain"]["max"][0] = 10.3;
  json["components"][4]["x_start"] = 5.0;
  json["components"][4]["x_end"] = 10.0;
  json["probes"] = nlohmann::json::array();
  json["run"]["end_time"] = t1 + 0.2;
  json = faster(json);
  const test::TempDir dir;
  run_scene(json, dir);
  const Table b = body_probe(dir);
  // z = a + s (t - tm) + c cos(w t) + d sin(w t), least squares (normal equations).
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  const double tm = 0.5 * (t0 + t1);
  int n = 0;
  for (std::size_t i = 0; i < b.rows(); ++i) {
    const double t = b["t"][i];
    if (t < t0 || t > t1) continue;
    const Eigen::Vector4d row(1, t - tm, std::cos(omega * t), std::sin(omega * t));
    N += row * row.transpose();
    r += row * b["y"][i];
    ++n;
  }
  ASSERT_GT(n, 100);
  const Eigen::Vector4d c = N.ldlt().solve(r);
  const double heave = std::hypot(c[2], c[3]);
  std::printf("box in long waves: heave amplitude %.4f m, wave amplitude %.4f m (%+.1f %%)\n",
              heave, H / 2, 100 * (heave / (H / 2) - 1));
  EXPECT_NEAR(heave / (H / 2), 1.0, 0.10)
      << "heave amplitude " << heave << " m, wave amplitude " << H / 2 << " m";
}

// Contact with another body (issue 15, point 2): two dense boxes of the sinking scene,
// the upper released 0.1 m above the lower, both free: the lower lands on the bed, the
// upper on the lower, and from 2 s on the upper's bottom face stays on the lower's top
// face within 0.1 dp, neither sunk into the other.
TEST(RigidBody, BoxStackedOnAnotherBodyRestsOnIt) {
  auto json = faster(test::shipped_scene("sinking_box2d.json"));
  json["discretisation"]["spacing"] = 0.02;
  json["geometry"][2]["min"] = {0.4, 0.1};
  json["geometry"][2]["max"] = {0.6, 0.2};
  json["geometry"].push_back({{"type", "wall_block"},
                              {"name", "upper"},
                              {"min", {0.42, 0.3}},
                              {"max", {0.58, 0.4}},
                              {"displaces_fluid", true}});
  json["components"][2]["name"] = "lower";
  json["components"].push_back({{"type", "body.rigid"},
                                {"name", "upper"},
                                {"object", "upper"},
                                {"density", 2000},
                                {"dof", "planar"}});
  const test::TempDir dir;
  run_scene(json, dir);
  const Table lower = body_probe(dir, "box"), upper = body_probe(dir, "upper");
  const double dp = 0.02, H = 0.1;
  ASSERT_EQ(lower.rows(), upper.rows());
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < lower.rows(); ++i) {
    if (lower["t"][i] < 2.0) continue;
    const double gap = (upper["y"][i] - H / 2) - (lower["y"][i] + H / 2);
    lo = std::min(lo, gap), hi = std::max(hi, gap);
  }
  ASSERT_TRUE(std::isfinite(lo));
  EXPECT_GT(lo, -0.1 * dp) << "the upper box sank into the lower one";
  EXPECT_LT(hi, 0.1 * dp) << "the upper box does not rest on the lower one";
  EXPECT_NEAR(mean(lower, "y", 2.0, 3.0), H / 2, 0.1 * dp) << "the lower box is not on the bed";
}

}  // namespace
}  // namespace flumen
