// The seed's interpolation test (slides 39-41; docs/physics/diagnostics.md 9.1): f = 1 + 4x^2 +
// 4y^2 on a particle set with a free edge, lattice perturbed by 0-30 % of dp; plain SPH, Shepard,
// and the first-order kernel-gradient correction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../plugins/corrections/kernel_gradient_correction.hpp"
#include "flumen/cell_linked_list.hpp"
#include "flumen/plugin_catalog.hpp"

namespace flumen {
namespace {

struct Errors {
  double interior = 0, edge = 0, interior_max = 0, edge_max = 0;
};

struct Result {
  Errors value, shepard, gradient, corrected, corrected_linear;
  std::size_t fallbacks = 0;
};

// n x n particles on [0, 1]^2 (dp = 1/n, V = dp^2), each coordinate moved by
// U(-eps, eps) dp; cubic spline, h = 1.3 dp. Absolute L2 errors over the interior (more
// than 2h from the edge) and over the 2h band along the edge.
Result interpolate(int n, double eps, unsigned seed) {
  static PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  static auto library = catalog.load(*catalog.find("kernel.cubic_spline"));
  SceneConstants constants;
  constants.dimension = 2;
  const auto kernel =
      library->registry.find("kernel.cubic_spline")
          ->make_kernel(Parameters(std::map<std::string, ParameterValue>{}), constants);
  const double dp = 1.0 / n, h = 1.3 * dp, radius = 2 * h;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-eps, eps);
  std::vector<Vec<2>> x;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      x.emplace_back((i + 0.5 + u(random)) * dp, (j + 0.5 + u(random)) * dp);
  CellLinkedList<2> cells;
  cells.configure(Vec<2>::Constant(-0.1), Vec<2>::Constant(1.1), radius);
  cells.build(x);
  NeighbourList nl;
  cells.find_neighbours(x, radius, *kernel, h, nl);
  const std::size_t N = x.size();
  std::vector<double> V(N, dp * dp), f(N), linear(N);
  for (std::size_t i = 0; i < N; ++i) {
    f[i] = 1 + 4 * x[i].squaredNorm();
    linear[i] = 0.3 - 2 * x[i][0] + 5 * x[i][1];
  }
  std::vector<Eigen::Matrix2d> L(N);
  Result r;
  r.fallbacks = corrections::kernel_gradient_correction<2>(x, V, nl, {}, 1e-3, L);
  const double w0 = kernel->value(0, h);
  std::size_t n_in = 0, n_edge = 0;
  auto add = [&](Errors& e, double err, bool edge) {
    (edge ? e.edge : e.interior) += err * err;
    (edge ? e.edge_max : e.interior_max) = std::max(edge ? e.edge_max : e.interior_max, err);
  };
  for (std::size_t i = 0; i < N; ++i) {
    const double d = std::min({x[i][0], x[i][1], 1 - x[i][0], 1 - x[i][1]});
    const bool edge = d < 2 * h;
    (edge ? n_edge : n_in) += 1;
    double sf = f[i] * w0 * V[i], sw = w0 * V[i];
    Vec<2> grad = Vec<2>::Zero();
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      const std::uint32_t j = nl.j[k];
      sf += f[j] * nl.w[k] * V[j];
      sw += nl.w[k] * V[j];
      grad += (f[j] * V[j] * nl.f[k]) * (x[i] - x[j]);  // seed eq. 16
    }
    const Vec<2> exact(8 * x[i][0], 8 * x[i][1]);
    const Vec<2> corrected = corrections::corrected_gradient<2>(i, x, V, f, nl, {}, L[i]);
    const Vec<2> corrected_linear =
        corrections::corrected_gradient<2>(i, x, V, linear, nl, {}, L[i]);
    add(r.value, std::abs(sf - f[i]), edge);
    add(r.shepard, std::abs(sf / sw - f[i]), edge);
    add(r.gradient, (grad - exact).norm(), edge);
    add(r.corrected, (corrected - exact).norm(), edge);
    add(r.corrected_linear, (corrected_linear - Vec<2>(-2, 5)).norm(), edge);
  }
  for (Errors* e : {&r.value, &r.shepard, &r.gradient, &r.corrected, &r.corrected_linear}) {
    e->interior = std::sqrt(e->interior / n_in);
    e->edge = std::sqrt(e->edge / n_edge);
  }
  return r;
}

TEST(SeedInterpolationTest, CorrectedGradientIsExactForLinearFieldsAndFixesTheEdge) {
  std::printf(
      "n = 40, cubic spline h = 1.3 dp; absolute L2 (max) errors, interior / 2h edge band\n");
  std::printf(
      "  eps    <f>                     Shepard <f>             <grad f>                corrected "
      "grad f\n");
  for (double eps : {0.0, 0.1, 0.2, 0.3}) {
    // Given the lattice perturbed by eps dp,
    const Result r = interpolate(40, eps, 1);
    auto cell = [](const Errors& e) {
      static char s[4][64];
      static int k = 0;
      k = (k + 1) % 4;
      std::snprintf(s[k], 64, "%.1e (%.1e) / %.1e (%.1e)", e.interior, e.interior_max, e.edge,
                    e.edge_max);
      return s[k];
    };
    std::printf("  %.1f  %s  %s  %s  %s  [%zu fallbacks]\n", eps, cell(r.value), cell(r.shepard),
                cell(r.gradient), cell(r.corrected), r.fallbacks);
    // Then the corrected gradient of a linear field is exact to round-off everywhere,
    EXPECT_LT(r.corrected_linear.interior_max, 1e-10) << "eps = " << eps;
    EXPECT_LT(r.corrected_linear.edge_max, 1e-10) << "eps = " << eps;
    EXPECT_EQ(r.fallbacks, 0u);
    // and near the edge its error for f is at most a tenth of the uncorrected one.
    EXPECT_LE(r.corrected.edge, 0.1 * r.gradient.edge) << "eps = " << eps;
    EXPECT_LE(r.corrected.edge_max, 0.1 * r.gradient.edge_max) << "eps = " << eps;
  }
}

TEST(SeedInterpolationTest, ConvergenceOrdersOfPhysics91) {
  // Orders between n = 20, 40, 80 (docs/physics/diagnostics.md 9.1; within +-0.3): on the
  // disordered set (eps = 0.25) Shepard and the corrected gradient are O(dp) interior and in the
  // edge band, the plain gradient diverges as O(1/dp); on the lattice the plain value is O(dp^2) in
  // the interior.
  Result r[3], lattice[3];
  const int ns[3] = {20, 40, 80};
  for (int k = 0; k < 3; ++k)
    r[k] = interpolate(ns[k], 0.25, 1), lattice[k] = interpolate(ns[k], 0, 1);
  auto order = [](double coarse, double fine) { return std::log2(coarse / fine); };
  const double o_shepard = order(r[0].shepard.interior, r[2].shepard.interior) / 2;
  const double o_corr = order(r[0].corrected.interior, r[2].corrected.interior) / 2;
  const double o_corr_edge = order(r[0].corrected.edge, r[2].corrected.edge) / 2;
  const double o_grad = order(r[0].gradient.interior, r[2].gradient.interior) / 2;
  const double o_value = order(lattice[0].value.interior, lattice[2].value.interior) / 2;
  std::printf(
      "orders (n = 20 -> 80): Shepard %.2f, corrected grad %.2f (edge %.2f), plain grad "
      "%.2f (disordered); plain value on the lattice %.2f\n",
      o_shepard, o_corr, o_corr_edge, o_grad, o_value);
  EXPECT_NEAR(o_shepard, 1, 0.3);
  EXPECT_NEAR(o_corr, 1, 0.3);
  EXPECT_NEAR(o_corr_edge, 1, 0.3);
  EXPECT_NEAR(o_grad, -1, 0.3);
  EXPECT_NEAR(o_value, 2, 0.3);
}

}  // namespace
}  // namespace flumen
