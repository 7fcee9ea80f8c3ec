// Wendland C2 kernel ("Wendland quintic"; Wendland 1995), support 2h.
#include <cmath>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// 2D/3D: w(q) = (1 - q/2)^4 (1 + 2q), w'(q) = -5 q (1 - q/2)^3, sigma = 7/(4 pi), 21/(16 pi).
// 1D:    w(q) = (1 - q/2)^3 (1 + 1.5q), w'(q) = -3 q (1 - q/2)^2, sigma = 5/8
// (docs/physics/kernels.md 1.4).
struct WendlandC2Kernel {
  static constexpr double kSupport = 2.0;
  bool one_d = false;
  double sigma(int d) const {
    return d == 1   ? 5.0 / 8.0
           : d == 2 ? 7.0 / (4.0 * std::numbers::pi)
                    : 21.0 / (16.0 * std::numbers::pi);
  }
  double w(double q) const {
    if (q >= 2) return 0;
    const double t = 1 - 0.5 * q;
    return one_d ? t * t * t * (1 + 1.5 * q) : t * t * t * t * (1 + 2 * q);
  }
  double dw_over_q(double q) const {
    if (q >= 2) return 0;
    const double t = 1 - 0.5 * q;
    return one_d ? -3 * t * t : -5 * t * t * t;
  }
};

}  // namespace

void register_wendland_c2(Registry& registry) {
  registry.add_kernel(
      {"kernel.wendland_c2",
       "kernel",
       "Wendland C2, support 2h; no pairing instability; use h = 1.3-2.0 dp",
       "Wendland (1995) Adv. Comput. Math. 4:389; Dehnen & Aly (2012) MNRAS 425:1068",
       "W(r, h) = sigma_d / h^d w(q), q = r/h < 2\n"
       "2D, 3D: w = (1 - q/2)^4 (1 + 2q), sigma_d = 7/(4 pi), 21/(16 pi)\n"
       "1D:     w = (1 - q/2)^3 (1 + 1.5q), sigma_1 = 5/8",
       {}},
      [](const Parameters&, const SceneConstants& c) {
        WendlandC2Kernel k;
        k.one_d = c.dimension == 1;
        return std::make_unique<RadialKernel<WendlandC2Kernel>>(k, c.dimension);
      });
}

}  // namespace flumen::kernels
