// Wendland C2 kernel ("Wendland quintic"; Wendland 1995), support 2h.
#include <cmath>
#include <memory>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// 2D/3D: w(q) = (1 - q/2)^4 (1 + 2q), w'(q) = -5 q (1 - q/2)^3, sigma = 7/(4 pi), 21/(16 pi).
// 1D:    w(q) = (1 - q/2)^3 (1 + 1.5q), w'(q) = -3 q (1 - q/2)^2, sigma = 5/8
// (docs/physics/kernels.md 1.4). Without branches (t = 0 for q >= 2; + 0.0 makes the
// derivative +0 there, as a branch returning 0 did) and with the 1D form a type of its
// own, so that the batch evaluation is vectorised (the plugin is built without trapping
// math, which lets the compiler evaluate both sides of the clamp): the same operations per
// pair as before, the same values.
template <bool OneD>
struct WendlandC2Kernel {
  static constexpr double kSupport = 2.0;
  double sigma(int d) const {
    return d == 1   ? 5.0 / 8.0
           : d == 2 ? 7.0 / (4.0 * std::numbers::pi)
                    : 21.0 / (16.0 * std::numbers::pi);
  }
  static double clamped(double q) {
    const double t = 1 - 0.5 * q;
    return t > 0.0 ? t : 0.0;
  }
  double w(double q) const {
    const double t = clamped(q);
    if constexpr (OneD) return t * t * t * (1 + 1.5 * q);
    return t * t * t * t * (1 + 2 * q);
  }
  double dw_over_q(double q) const {
    const double t = clamped(q);
    if constexpr (OneD) return -3 * t * t + 0.0;
    return -5 * t * t * t + 0.0;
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
        std::unique_ptr<Kernel> k;
        if (c.dimension == 1)
          k = std::make_unique<RadialKernel<WendlandC2Kernel<true>>>(WendlandC2Kernel<true>{}, 1);
        else
          k = std::make_unique<RadialKernel<WendlandC2Kernel<false>>>(WendlandC2Kernel<false>{},
                                                                      c.dimension);
        return k;
      });
}

}  // namespace flumen::kernels
