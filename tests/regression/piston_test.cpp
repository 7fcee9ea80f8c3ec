// Moving walls (issue 3): a piston and a hinged flap started impulsively in a closed,
// water-filled channel, per wall method.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

struct MovingWallCase {
  const char* wall_method;
  double tolerance;  // on the rises, relative; negative: reported, not asserted
  double closest;    // dp: no fluid particle closer to a wall (the moving face or the channel)
  // Walls outside the SPH sums (repulsive, ghost, semi-analytic): the force comes from the
  // component's own probe file (columns fx_<object>, ...), else from probe.wall_force.
  const char* force_file = nullptr;
  bool surface_walls = false;  // ghost / semi-analytic: one marker layer, free-slip viscosity
  const char* form = nullptr;  // boundary.repulsive "form"
};

void PrintTo(const MovingWallCase& c, std::ostream* os) {
  *os << c.wall_method << (c.form ? std::string(" ") + c.form : std::string());
}

std::string case_name(const ::testing::TestParamInfo<MovingWallCase>& info) {
  std::string n = info.param.wall_method;
  n = n.substr(n.find('.') + 1);
  return info.param.form ? n + "_" + info.param.form : n;
}

// Columns of a force probe file by name, and its rows.
struct ForceTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

ForceTable read_force_table(const std::string& path) {
  ForceTable t;
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) t.names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    t.rows.emplace_back();
    while (std::getline(row, cell, ',')) t.rows.back().push_back(std::stod(cell));
  }
  return t;
}

struct MovingWallRun {
  ForceTable forces;
  std::string suffix;  // "" (probe.wall_force) or "_<object>"
  ParticleSnapshot end;
  double c0 = 0;
};

// Runs a shipped scene whose components/4 is the wall method and whose object `object`
// moves, with the settings the method needs.
MovingWallRun run_moving_wall(const char* scene_name, const std::string& object,
                              const MovingWallCase& c) {
  auto json = test::shipped_scene(scene_name);
  json["components"][4]["type"] = c.wall_method;
  if (c.force_file) json["components"][4]["force_interval"] = 0.002;
  if (c.surface_walls) json["geometry"][1]["layers"] = 1;
  if (c.form) json["components"][4]["form"] = c.form;
  const test::SceneFile scene(json);
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(scene.path), catalog);
  MovingWallRun r;
  r.c0 = sim->plan().sound_speed;
  RunOptions o;
  o.out_dir = scene.dir.file("out");
  o.progress = false;
  sim->run(o);
  const std::string file =
      c.force_file ? c.force_file : json["probes"][0]["name"].get<std::string>() + ".csv";
  r.forces = read_force_table(scene.dir.file("out/probes/" + file));
  r.suffix = c.force_file ? "_" + object : "";
  r.end = sim->snapshot();
  return r;
}

// Smallest distance of a fluid particle to the walls, in units of dp (negative: it has
// crossed one): to the moving face (point x0, unit normal n into the fluid) and to the
// channel's floor, lid and far wall (0 <= z <= H, x <= L).
struct Closest {
  double moving = INFINITY, channel = INFINITY;
};
Closest closest_to_walls(const ParticleSnapshot& s, const std::array<double, 2>& x0,
                         const std::array<double, 2>& n, double dp) {
  const double H = 0.5, L = 2.0;
  Closest c;
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.kind[i] != 0) continue;
    const double x = s.position[i][0], z = s.position[i][1];
    c.moving = std::min(c.moving, ((x - x0[0]) * n[0] + (z - x0[1]) * n[1]) / dp);
    c.channel = std::min({c.channel, z / dp, (H - z) / dp, (L - x) / dp});
  }
  return c;
}

class Piston2D : public ::testing::TestWithParam<MovingWallCase> {};

// Linear acoustics (a piston started at speed U into fluid at rest): a front carrying
// the pressure rise rho0 c0 U travels at c0; until it returns from the far wall at
// t = 2 L / c0 the fluid force on the piston, per metre of span, is
//   F = rho0 g H^2 / 2 + rho0 c0 U H.
TEST_P(Piston2D, PressureRiseIsRhoC0U) {
  const auto& c = GetParam();
  const auto r = run_moving_wall("piston2d.json", "piston", c);
  const auto fx = r.forces.column("fx" + r.suffix);
  const double rho0 = 1000, g = 9.81, H = 0.5, U = 0.1, L = 2.0, dp = 0.02;
  const double hydro = 0.5 * rho0 * g * H * H, rise = rho0 * r.c0 * U * H;
  const double t_back = 2 * L / r.c0;
  double sum = 0;
  int n = 0;
  for (const auto& row : r.forces.rows)
    if (row[0] >= 0.15 * t_back && row[0] <= 0.6 * t_back) sum += -row[fx], ++n;  // pushes -x
  ASSERT_GT(n, 5);
  const double plateau = sum / n, initial = -r.forces.rows.front()[fx];
  // The returning front: first sample after 0.6 t_back above the plateau by half the rise.
  double t_arrival = NAN;
  for (const auto& row : r.forces.rows)
    if (row[0] > 0.6 * t_back && -row[fx] > plateau + 0.5 * rise) {
      t_arrival = row[0];
      break;
    }
  const double measured_rise = plateau - initial;
  const auto closest = closest_to_walls(r.end, {U * r.end.time, 0}, {1, 0}, dp);
  std::printf(
      "%s%s%s: c0 = %.2f m/s; initial force %.1f N/m (hydrostatic %.1f); rise %.1f N/m (linear "
      "acoustics %.1f, %+.1f %%); front back at %.4f s (2L/c0 = %.4f s); closest fluid to the "
      "piston %.2f dp, to the channel %.2f dp\n",
      c.wall_method, c.form ? " " : "", c.form ? c.form : "", r.c0, initial, hydro, measured_rise,
      rise, 100 * (measured_rise / rise - 1), t_arrival, t_back, closest.moving, closest.channel);
  EXPECT_GE(closest.moving, c.closest);
  EXPECT_GE(closest.channel, c.closest);
  if (c.tolerance < 0) return;
  EXPECT_NEAR(initial, hydro, 0.05 * hydro) << "initial hydrostatic force";
  EXPECT_NEAR(measured_rise, rise, c.tolerance * rise);
  EXPECT_NEAR(t_arrival, t_back, 0.1 * t_back);
}

class Flap2D : public ::testing::TestWithParam<MovingWallCase> {};

// A flap hinged at the floor, rotating at omega from rest, in the closed channel of the
// piston (linear acoustics, no free surface). The wall velocity omega z splits into the
// depth mean U0 = omega H/2, a plane front of pressure rho0 c0 U0, and channel modes
// cos(n pi z/H) (odd n, U_n = -4 omega H/(n pi)^2) whose wall pressure after an
// impulsive start is rho0 c0 U_n J0(n pi c0 t/H) (the Klein-Gordon response of a
// waveguide mode). The modes integrate to zero over the flap, so until the front returns
// (t < 2L/c0) the force rise per metre of span is exactly rho0 c0 omega H^2/2, and the
// torque rise about the hinge is
//   rho0 c0 omega H^3 [1/4 + sum_{n odd} 8/(n pi)^4 J0(n pi c0 t/H)]  (H^3/3 at t = 0).
TEST_P(Flap2D, ForceAndTorqueRiseAgainstLinearAcoustics) {
  const auto& c = GetParam();
  const auto r = run_moving_wall("flap2d.json", "flap", c);
  const auto& F = r.forces;
  const auto fx = F.column("fx" + r.suffix), fy = F.column("fy" + r.suffix),
             tz = F.column("tz" + r.suffix), cx = F.column("cx" + r.suffix),
             cy = F.column("cy" + r.suffix);
  const double rho0 = 1000, g = 9.81, H = 0.5, L = 2.0, omega = 0.2, dp = 0.02;
  const double t_back = 2 * L / r.c0, pi = std::numbers::pi;
  auto torque_theory = [&](double t) {
    double s = 0.25;
    for (int n = 1; n < 200; n += 2)
      s += 8 / std::pow(n * pi, 4) * std::cyl_bessel_j(0.0, n * pi * r.c0 * t / H);
    return rho0 * r.c0 * omega * H * H * H * s;
  };
  // Force along -x (the fluid pushes the flap back) and torque about the hinge (0, 0):
  // T_hinge = T_c + (c - 0) x F.
  auto force = [&](const std::vector<double>& row) { return -row[fx]; };
  auto torque = [&](const std::vector<double>& row) {
    return row[tz] + row[cx] * row[fy] - row[cy] * row[fx];
  };
  double sum_f = 0, sum_t = 0, sum_theory = 0;
  int n = 0;
  for (const auto& row : F.rows)
    if (row[0] >= 0.15 * t_back && row[0] <= 0.6 * t_back)
      sum_f += force(row), sum_t += torque(row), sum_theory += torque_theory(row[0]), ++n;
  ASSERT_GT(n, 5);
  const auto& first = F.rows.front();
  const double f_rise = sum_f / n - force(first), t_rise = sum_t / n - torque(first);
  const double f_expected = 0.5 * rho0 * r.c0 * omega * H * H, t_expected = sum_theory / n;
  const double f_hydro = 0.5 * rho0 * g * H * H, t_hydro = rho0 * g * H * H * H / 6;
  // The flap face turned clockwise by omega t: normal (cos, -sin) through the hinge.
  const double angle = omega * r.end.time;
  const auto closest = closest_to_walls(r.end, {0, 0}, {std::cos(angle), -std::sin(angle)}, dp);
  std::printf(
      "%s%s%s: force rise %.1f N/m (linear acoustics %.1f, %+.1f %%), torque rise about the "
      "hinge %.1f N m/m (%.1f, %+.1f %%); initial force %.1f, torque %.1f (hydrostatic %.1f, "
      "%.1f); closest fluid to the flap %.2f dp, to the channel %.2f dp\n",
      c.wall_method, c.form ? " " : "", c.form ? c.form : "", f_rise, f_expected,
      100 * (f_rise / f_expected - 1), t_rise, t_expected, 100 * (t_rise / t_expected - 1),
      force(first), torque(first), f_hydro, t_hydro, closest.moving, closest.channel);
  EXPECT_GE(closest.moving, c.closest);
  EXPECT_GE(closest.channel, c.closest);
  if (c.tolerance < 0) return;
  EXPECT_NEAR(force(first), f_hydro, 0.05 * f_hydro);
  EXPECT_NEAR(torque(first), t_hydro, 0.05 * t_hydro);
  EXPECT_NEAR(f_rise, f_expected, c.tolerance * f_expected);
  EXPECT_NEAR(t_rise, t_expected, c.tolerance * t_expected);
}

// Repulsive walls do not start in equilibrium (the wall force balances the kernel
// deficiency of the pressure sum only after the fluid has moved, docs/validation.md):
// their rises are reported, and only that no fluid passes the moving wall is asserted.
// Closest approach: 0.1 dp for all but dynamic walls, whose fluid particle in the corner
// between the sliding piston and the floor is pressed 0.11 dp into the floor surface
// (measured; it stays above the first wall layer at -0.5 dp): -0.25 dp stated.
const auto kMovingWallCases = ::testing::Values(
    MovingWallCase{"boundary.dummy", 0.08, 0.1}, MovingWallCase{"boundary.dynamic", 0.08, -0.25},
    MovingWallCase{"boundary.repulsive", -1, 0.1, "repulsive_wall_forces.csv", false, "kajtar2009"},
    MovingWallCase{"boundary.repulsive", -1, 0.1, "repulsive_wall_forces.csv", false, "kos1999"},
    MovingWallCase{"boundary.ghost", 0.08, 0.1, "ghost_wall_forces.csv", true},
    MovingWallCase{"boundary.semi_analytic", 0.08, 0.1, "semi_analytic_wall_forces.csv", true});
INSTANTIATE_TEST_SUITE_P(WallMethods, Piston2D, kMovingWallCases, case_name);
INSTANTIATE_TEST_SUITE_P(WallMethods, Flap2D, kMovingWallCases, case_name);

}  // namespace
}  // namespace flumen
