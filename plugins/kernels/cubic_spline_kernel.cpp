// Cubic B-spline kernel (Monaghan 1992; seed eq. 10), support 2h.
#include <cmath>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// w(q) = 1 - 1.5 q^2 + 0.75 q^3 (q < 1), 0.25 (2 - q)^3 (1 <= q < 2), 0 beyond;
// sigma = 2/3, 10/(7 pi), 1/pi in 1D, 2D, 3D (seed eq. 10; docs/physics/kernels.md 1.1).
struct CubicSplineKernel {
  static constexpr double kSupport = 2.0;
  double sigma(int d) const {
    return d == 1 ? 2.0 / 3.0 : d == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;
  }
  double w(double q) const {
    if (q < 1) return 1 - 1.5 * q * q + 0.75 * q * q * q;
    if (q < 2) {
      const double t = 2 - q;
      return 0.25 * t * t * t;
    }
    return 0;
  }
  // w'(q)/q: -3 + 2.25 q (q < 1), -0.75 (2 - q)^2 / q (1 <= q < 2).
  double dw_over_q(double q) const {
    if (q < 1) return -3 + 2.25 * q;
    if (q < 2) {
      const double t = 2 - q;
      return -0.75 * t * t / q;
    }
    return 0;
  }
};

}  // namespace

void register_cubic_spline(Registry& registry) {
  registry.add_kernel(
      {"kernel.cubic_spline",
       "kernel",
       "cubic B-spline, support 2h; use h = 1.2-1.5 dp (pairing beyond)",
       "seed eq. (10); Monaghan (1992) Annu. Rev. Astron. Astrophys. 30:543",
       "W(r, h) = sigma_d / h^d w(q), q = r/h\n"
       "w = 1 - 1.5 q^2 + 0.75 q^3 (q < 1); 0.25 (2 - q)^3 (1 <= q < 2); 0 (q >= 2)\n"
       "sigma_d = 2/3, 10/(7 pi), 1/pi (d = 1, 2, 3)",
       {}},
      [](const Parameters&, const SceneConstants& c) {
        return std::make_unique<RadialKernel<CubicSplineKernel>>(CubicSplineKernel{}, c.dimension);
      });
}

}  // namespace flumen::kernels
