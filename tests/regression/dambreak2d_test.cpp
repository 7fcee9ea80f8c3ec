// 2D dam break surge front against Koshizuka & Oka (1996), 0.5 <= T <= 2.5.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(DamBreak2D, SurgeFrontWithinTenPercentOfKoshizukaOka) {
  // Given the shipped scene at its CI resolution (dp = L/40),
  test::TempDir out;
  const auto r =
      test::run_flumen("run " FLUMEN_SOURCE_DIR "/configs/dambreak2d.json --out " +
                       out.path().string() + " --set output.frame_interval=0 --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // When the front x_f(t) is made nondimensional, Z = x_f/L, T = t sqrt(2 g / L),
  const double L = 0.146, g = 9.81;
  auto sim = read_csv(out.file("probes/front.csv"));
  for (auto& [t, x] : sim) t *= std::sqrt(2 * g / L), x /= L;
  const auto exp =
      read_csv(FLUMEN_TEST_DATA_DIR "/dambreak2d_surge_front_koshizuka_oka1996_exp_pysph.csv");
  // Then the mean relative error against the experiment over 0.5 <= T <= 2.5 is at most 10 %.
  double sum = 0;
  int n = 0;
  for (const auto& [T, Z] : exp) {
    if (T < 0.5 || T > 2.5) continue;
    const double z = interpolate(sim, T);
    ASSERT_TRUE(std::isfinite(z)) << "no front sample at T = " << T;
    std::printf("T = %.3f  Z_exp = %.3f  Z_sph = %.3f  rel. error = %+.3f\n", T, Z, z, (z - Z) / Z);
    sum += std::abs(z - Z) / Z;
    ++n;
  }
  ASSERT_GE(n, 5);
  const double mean = sum / n;
  std::printf("mean relative error of the front over 0.5 <= T <= 2.5: %.4f (%d points)\n", mean, n);
  EXPECT_LE(mean, 0.10);
}

}  // namespace
}  // namespace flumen
