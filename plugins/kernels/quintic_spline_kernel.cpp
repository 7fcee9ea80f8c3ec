// Quintic spline kernel (Morris, Fox & Zhu 1997), support 3h.
#include <cmath>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// w(q) = (3 - q)^5 - 6 (2 - q)^5 + 15 (1 - q)^5, each term only where its base is
// positive; w'(q) = -5 (3 - q)^4 + 30 (2 - q)^4 - 75 (1 - q)^4 likewise;
// sigma = 1/120, 7/(478 pi), 1/(120 pi) (docs/physics/kernels.md 1.3; Liu & Liu's 3D 3/(359 pi) is
// 0.28 % off).
struct QuinticSplineKernel {
  static constexpr double kSupport = 3.0;
  static double sigma(int d) {
    return d == 1   ? 1.0 / 120.0
           : d == 2 ? 7.0 / (478.0 * std::numbers::pi)
                    : 1.0 / (120.0 * std::numbers::pi);
  }
  static double p5(double t) { return t > 0 ? t * t * t * t * t : 0.0; }
  static double p4(double t) { return t > 0 ? t * t * t * t : 0.0; }
  double w(double q) const {
    if (q >= 3) return 0;
    return p5(3 - q) - 6 * p5(2 - q) + 15 * p5(1 - q);
  }
  double dw_over_q(double q) const {
    if (q >= 3) return 0;
    // w'(q)/q is finite at q = 0: w'(q) = -5 (3-q)^4 + 30 (2-q)^4 - 75 (1-q)^4 vanishes
    // there and is odd to first order; below q = 1e-6 use the limit w''(0).
    if (q < 1e-6) return 20 * 27 - 120 * 8 + 300;  // w''(0) = 20*3^3 - 120*2^3 + 300*1
    return (-5 * p4(3 - q) + 30 * p4(2 - q) - 75 * p4(1 - q)) / q;
  }
};

}  // namespace

void register_quintic_spline(Registry& registry) {
  registry.add_kernel(
      {"kernel.quintic_spline",
       "kernel",
       "quintic spline, support 3h; closer to the Gaussian than the cubic; use h = 1.0-1.3 dp",
       "Morris, Fox & Zhu (1997) J. Comput. Phys. 136:214; docs/physics/kernels.md 1.3",
       "W(r, h) = sigma_d / h^d w(q), q = r/h < 3\n"
       "w = (3 - q)^5 - 6 (2 - q)^5 + 15 (1 - q)^5 (each term where its base is positive)\n"
       "sigma_d = 1/120, 7/(478 pi), 1/(120 pi) (d = 1, 2, 3)",
       {}},
      [](const Parameters&, const SceneConstants& c) {
        return std::make_unique<RadialKernel<QuinticSplineKernel>>(QuinticSplineKernel{},
                                                                   c.dimension);
      });
}

}  // namespace flumen::kernels
