// Generic kernel harness over every registered kernel (seed eqs. 5-8, 15-16;
// docs/physics/kernels.md 1.6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "flumen/plugin_catalog.hpp"

namespace flumen {
namespace {

struct KernelCase {
  std::string name;
  std::shared_ptr<LoadedLibrary> library;  // keeps the code loaded
  const RegistryEntry* entry;
};

std::vector<KernelCase> all_kernels() {
  static PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  std::vector<KernelCase> v;
  for (const auto& e : catalog.entries())
    if (e.info.kind == "kernel") {
      auto lib = catalog.load(e);
      v.push_back({e.info.name, lib, lib->registry.find(e.info.name)});
    }
  return v;
}

std::unique_ptr<Kernel> make(const KernelCase& k, int dimension) {
  std::map<std::string, ParameterValue> values;
  for (const auto& s : k.entry->info.schema) values[s.key] = s.default_value;
  SceneConstants c;
  c.dimension = dimension;
  return k.entry->make_kernel(Parameters(values), c);
}

// Integral of g(r) over [0, kappa h], with 8-point Gauss-Legendre on panels of width
// h/600, so that the kernels' breakpoints q = 1, 2, 3 are panel edges.
template <class G>
double radial_integral(G g, double h, double kappa) {
  static const double xg[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                               0.7966664774136267,  0.9602898564975363};
  static const double wg[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  const int panels = 600 * static_cast<int>(std::lround(kappa));
  const double width = h / 600;
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double a = p * width, mid = a + 0.5 * width;
    for (int k = 0; k < 8; ++k) sum += 0.5 * width * wg[k] * g(mid + 0.5 * width * xg[k]);
  }
  return sum;
}

double sphere_area(int d) {
  return d == 1 ? 2 : d == 2 ? 2 * std::numbers::pi : 4 * std::numbers::pi;
}

TEST(KernelHarness, CoversTheShippedKernels) {
  std::set<std::string> names;
  for (const auto& k : all_kernels()) names.insert(k.name);
  for (const char* name : {"kernel.cubic_spline", "kernel.gaussian", "kernel.quintic_spline",
                           "kernel.wendland_c2", "kernel.wendland_c4"})
    EXPECT_TRUE(names.count(name)) << name;
}

TEST(KernelHarness, EveryKernelIsNormalisedIn1D2D3D) {
  const auto kernels = all_kernels();
  ASSERT_GE(kernels.size(), 5u);
  for (const auto& k : kernels)
    for (int d = 1; d <= 3; ++d) {
      const auto W = make(k, d);
      const double h = 0.7;
      const double integral = radial_integral(
          [&](double r) { return sphere_area(d) * std::pow(r, d - 1) * W->value(r, h); }, h,
          W->support_factor());
      EXPECT_NEAR(integral, 1.0, 1e-6) << k.name << " in " << d << "D";
    }
}

TEST(KernelHarness, CompactSupportAndPositivity) {
  for (const auto& k : all_kernels())
    for (int d = 1; d <= 3; ++d) {
      const auto W = make(k, d);
      const double h = 1.3, R = W->support_factor() * h;
      for (double r : {R, R * (1 + 1e-12), 1.5 * R, 10 * R}) {
        EXPECT_EQ(W->value(r, h), 0.0) << k.name << " r = " << r;
        EXPECT_EQ(W->gradient_factor(r, h), 0.0) << k.name << " r = " << r;
      }
      for (int s = 0; s < 1000; ++s) {
        const double r = R * s / 1000.0;
        EXPECT_GE(W->value(r, h), 0.0) << k.name;
        EXPECT_LE(W->gradient_factor(r, h), 0.0) << k.name << ": F = W'/r must be <= 0";
      }
    }
}

TEST(KernelHarness, GradientMatchesFiniteDifference) {
  for (const auto& k : all_kernels())
    for (int d = 1; d <= 3; ++d) {
      const auto W = make(k, d);
      const double h = 1.0, R = W->support_factor() * h, step = 1e-6;
      double scale = 0;
      for (int s = 1; s < 1000; ++s)
        scale = std::max(scale, std::abs(W->gradient_factor(R * s / 1000, h) * R * s / 1000));
      for (int s = 1; s < 400; ++s) {
        const double r = R * s / 400.0 + 1e-4;
        if (std::abs(r - std::round(r)) < 1e-4 || r + step >= R)
          continue;  // breakpoints and the edge
        const double fd = (W->value(r + step, h) - W->value(r - step, h)) / (2 * step);
        EXPECT_NEAR(W->gradient_factor(r, h) * r, fd, 1e-7 * scale)
            << k.name << " " << d << "D r = " << r;
      }
    }
}

TEST(KernelHarness, BatchEqualsScalarAndGradientIsAntisymmetric) {
  for (const auto& k : all_kernels()) {
    const auto W = make(k, 2);
    const double h = 0.01;
    std::vector<double> r, w(200), f(200);
    for (int s = 0; s < 200; ++s) r.push_back(W->support_factor() * h * s / 180.0);
    W->evaluate(r, h, w, f);
    for (int s = 0; s < 200; ++s) {
      EXPECT_NEAR(w[s], W->value(r[s], h), 1e-14 * std::abs(W->value(0, h))) << k.name;
      EXPECT_NEAR(f[s], W->gradient_factor(r[s], h), 1e-14 * std::abs(W->gradient_factor(0, h)))
          << k.name;
      // grad_i W_ij = F x_ij and grad_j W_ji = F x_ji: exact negatives.
      const double xi[2] = {0.3, -0.1}, xj[2] = {0.3 + 0.6 * r[s], -0.1 + 0.8 * r[s]};
      for (int c = 0; c < 2; ++c) EXPECT_EQ(f[s] * (xi[c] - xj[c]), -(f[s] * (xj[c] - xi[c])));
    }
  }
}

// Particle approximation (seed eq. 16) of f = 1 + 4x^2 + 4y^2 on a lattice of spacing dp,
// h = 1.3 dp, at particles at least one support away from the edge. Taylor expansion
// about x_i (exact, f is quadratic) and lattice symmetry give
//   <f>_i = S0 f_i + 4 S2,   <grad f>_i = A grad f_i,
// with S0 = sum V W, S2 = sum V W r^2 and A = -sum V F x_ij (x) x_ij. Their continuum
// values are 1, M2 = integral of r^2 W dV, and I. So, with delta the relative
// deviation of lattice sums from integrals (1-2 % at h/dp = 1.3 for the cubic spline,
// docs/physics/kernels.md 1.6; we allow delta = 3 %):
//   |<f> - f| <= 4 M2 + delta (f + 4 M2),   |<grad f> - grad f| <= delta |grad f|.
TEST(KernelHarness, ParticleApproximationOfQuadraticOnLattice) {
  const double delta = 0.03;
  for (const auto& k : all_kernels()) {
    const auto W = make(k, 2);
    const int n = 40;
    const double dp = 1.0 / n, h = 1.3 * dp, R = W->support_factor() * h, V = dp * dp;
    const double M2 =
        radial_integral([&](double r) { return 2 * std::numbers::pi * r * r * r * W->value(r, h); },
                        h, W->support_factor());
    double worst_f = 0, worst_g = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double xi = (a + 0.5) * dp, yi = (b + 0.5) * dp;
        if (xi < R || yi < R || xi > 1 - R || yi > 1 - R) continue;
        double fa = 0, gx = 0, gy = 0;
        for (int c = 0; c < n; ++c)
          for (int e = 0; e < n; ++e) {
            const double xj = (c + 0.5) * dp, yj = (e + 0.5) * dp;
            const double r = std::hypot(xi - xj, yi - yj);
            if (r >= R) continue;
            const double fj = 1 + 4 * xj * xj + 4 * yj * yj;
            fa += fj * W->value(r, h) * V;
            const double F = W->gradient_factor(r, h);
            gx += fj * F * (xi - xj) * V;
            gy += fj * F * (yi - yj) * V;
          }
        const double f = 1 + 4 * xi * xi + 4 * yi * yi;
        const double gnorm = std::hypot(8 * xi, 8 * yi);
        const double ef = std::abs(fa - f), eg = std::hypot(gx - 8 * xi, gy - 8 * yi);
        EXPECT_LE(ef, 4 * M2 + delta * (f + 4 * M2))
            << k.name << " at (" << xi << ", " << yi << ")";
        EXPECT_LE(eg, delta * gnorm + 1e-9) << k.name << " at (" << xi << ", " << yi << ")";
        worst_f = std::max(worst_f, ef / (4 * M2 + delta * (f + 4 * M2)));
        worst_g = std::max(worst_g, eg / gnorm);
      }
    std::printf(
        "%-22s 4 M2 = %.3e; worst |<f>-f| / bound = %.3f; worst |<grad f> - grad f|/|grad f| = "
        "%.4f\n",
        k.name.c_str(), 4 * M2, worst_f, worst_g);
  }
}

}  // namespace
}  // namespace flumen
