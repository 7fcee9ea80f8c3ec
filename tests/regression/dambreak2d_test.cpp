// 2D dam break surge front against Koshizuka & Oka (1996), 0.5 <= T <= 2.5, per wall method.
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

std::vector<std::pair<double, double>> read_csv(const std::string& path) {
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
    const auto comma = line.find(',');
    rows.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  return rows;
}

double interpolate(const std::vector<std::pair<double, double>>& v, double x) {
  for (std::size_t k = 1; k < v.size(); ++k)
    if (v[k].first >= x) {
      const double s = (x - v[k - 1].first) / (v[k].first - v[k - 1].first);
      return v[k - 1].second + s * (v[k].second - v[k - 1].second);
    }
  return NAN;
}

// Mean relative error of the nondimensional front Z = x_f/L against the experiment
// over 0.5 <= T <= 2.5 (T = t sqrt(2 g / L)), printing each point.
double front_error(const std::string& front_csv) {
  const double L = 0.146, g = 9.81;
  auto sim = read_csv(front_csv);
  for (auto& [t, x] : sim) t *= std::sqrt(2 * g / L), x /= L;
  const auto exp =
      read_csv(FLUMEN_TEST_DATA_DIR "/dambreak2d_surge_front_koshizuka_oka1996_exp_pysph.csv");
  double sum = 0;
  int n = 0;
  for (const auto& [T, Z] : exp) {
    if (T < 0.5 || T > 2.5) continue;
    const double z = interpolate(sim, T);
    if (!std::isfinite(z)) {
      ADD_FAILURE() << "no front sample at T = " << T;
      return NAN;
    }
    std::printf("T = %.3f  Z_exp = %.3f  Z_sph = %.3f  rel. error = %+.3f\n", T, Z, z, (z - Z) / Z);
    sum += std::abs(z - Z) / Z;
    ++n;
  }
  EXPECT_GE(n, 5);
  return sum / n;
}

TEST(DamBreak2D, SurgeFrontWithinTenPercentOfKoshizukaOka) {
  // Given the shipped scene as it is (dynamic walls, dp = L/40), run by the command,
  test::TempDir out;
  const auto r =
      test::run_flumen("run " FLUMEN_SOURCE_DIR "/configs/dambreak2d.json --out " +
                       out.path().string() + " --set output.frame_interval=0 --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Then the mean relative error of the front over 0.5 <= T <= 2.5 is at most 10 %.
  const double mean = front_error(out.file("probes/front.csv"));
  std::printf("mean relative error of the front over 0.5 <= T <= 2.5: %.4f\n", mean);
  EXPECT_LE(mean, 0.10);
}

struct FrontCase {
  const char* wall_method;
  double bound;           // on the mean relative error of the front
  const char* scene_set;  // JSON object of scene changes: {"path/with/slashes": value}
};

class DamBreakFront : public ::testing::TestWithParam<FrontCase> {};

nlohmann::json::json_pointer pointer(const std::string& path) {
  return nlohmann::json::json_pointer("/" + path);
}

TEST_P(DamBreakFront, SurgeFrontAgainstKoshizukaOka) {
  const auto& c = GetParam();
  // Given the shipped scene (dp = L/40) with the walls under test and the settings the
  // method needs (docs/scene-format.md, "Choosing a wall method"),
  auto json = test::shipped_scene("dambreak2d.json");
  json["components"][3]["type"] = c.wall_method;
  const auto changes = nlohmann::json::parse(c.scene_set);  // kept alive for items()
  for (const auto& [path, value] : changes.items()) json[pointer(path)] = value;
  // Run faster than the shipped scene: velocity Verlet at the scene's CFL 0.2 (one rate
  // evaluation a step, against two of the symplectic scheme) and the fluid terms in one
  // pass (fluid.wcsph, the same rates to round-off). Measured (2026-12-16), front error
  // with the shipped scheme and with this one: dummy 4.61 % and 4.62 %, repulsive 10.60 %
  // both, ghost 8.08 % and 8.24 %, semi-analytic 1.51 % and 1.55 % (1.79 % with velocity Verlet
  // since the consistent form acts on every wall, 2026-12-17).
  json["integrator"] = test::predicted_velocity_verlet(0.2);
  const test::SceneFile scene(test::fused_fluid_terms(json));
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  auto sim = Simulation::create(load_scene(scene.path), catalog);
  RunOptions o;
  o.out_dir = scene.dir.file("out");
  o.progress = false;
  sim->run(o);
  // Then the mean relative error of the front over 0.5 <= T <= 2.5 is within the bound
  // stated for the method (10 % except repulsive walls; docs/validation.md).
  const double mean = front_error(scene.dir.file("out/probes/front.csv"));
  std::printf("%s: mean relative error of the front over 0.5 <= T <= 2.5: %.4f (bound %.2f)\n",
              c.wall_method, mean, c.bound);
  EXPECT_LE(mean, c.bound);
}

// Measured (dp = L/40): dummy 4.6 %, repulsive 10.6 %, ghost (no slip) 8.2 %,
// semi-analytic 1.8 %; every method's front runs ahead of the experiment except the
// semi-analytic one with its no-slip wall term (free slip: 4.3 %).
INSTANTIATE_TEST_SUITE_P(
    WallMethods, DamBreakFront,
    ::testing::Values(FrontCase{"boundary.dummy", 0.10, "{}"},
                      FrontCase{"boundary.repulsive", 0.15, "{}"},
                      FrontCase{"boundary.ghost", 0.10,
                                R"({"geometry/1/layers": 1, "components/3/viscosity": "no_slip"})"},
                      FrontCase{"boundary.semi_analytic", 0.10,
                                R"({"geometry/1/layers": 1, "kernel/type": "kernel.wendland_c2",
                      "discretisation/smoothing_ratio": 2})"}),
    [](const auto& info) {
      std::string n = info.param.wall_method;
      return n.substr(n.find('.') + 1);
    });

}  // namespace
}  // namespace flumen
