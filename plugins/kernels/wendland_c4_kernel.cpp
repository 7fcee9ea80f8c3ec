// Wendland C4 kernel (Wendland 1995), support 2h.
#include <cmath>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// 2D/3D: w(q) = (1 - q/2)^6 (1 + 3q + 35q^2/12), w'(q) = -(14/3) q (1 + 2.5q) (1 - q/2)^5,
//        sigma = 9/(4 pi), 495/(256 pi);
// 1D:    w(q) = (1 - q/2)^5 (1 + 2.5q + 2q^2), w'(q) = -(7/2) q (1 + 2q) (1 - q/2)^4,
//        sigma = 3/4 (docs/physics/kernels.md 1.5; Dehnen & Aly 2012, table 1).
struct WendlandC4Kernel {
  static constexpr double kSupport = 2.0;
  bool one_d = false;
  double sigma(int d) const {
    return d == 1   ? 0.75
           : d == 2 ? 9.0 / (4.0 * std::numbers::pi)
                    : 495.0 / (256.0 * std::numbers::pi);
  }
  double w(double q) const {
    if (q >= 2) return 0;
    const double t = 1 - 0.5 * q, t2 = t * t, t4 = t2 * t2;
    return one_d ? t4 * t * (1 + 2.5 * q + 2 * q * q) : t4 * t2 * (1 + 3 * q + 35.0 / 12.0 * q * q);
  }
  double dw_over_q(double q) const {
    if (q >= 2) return 0;
    const double t = 1 - 0.5 * q, t2 = t * t, t4 = t2 * t2;
    return one_d ? -3.5 * (1 + 2 * q) * t4 : -14.0 / 3.0 * (1 + 2.5 * q) * t4 * t;
  }
};

}  // namespace

void register_wendland_c4(Registry& registry) {
  registry.add_kernel(
      {"kernel.wendland_c4",
       "kernel",
       "Wendland C4, support 2h; no pairing instability, smoother than C2; use h = 1.5-2.5 dp",
       "Wendland (1995) Adv. Comput. Math. 4:389; Dehnen & Aly (2012) MNRAS 425:1068; "
       "docs/physics/kernels.md 1.5",
       "W(r, h) = sigma_d / h^d w(q), q = r/h < 2\n"
       "2D, 3D: w = (1 - q/2)^6 (1 + 3q + 35 q^2/12), sigma_d = 9/(4 pi), 495/(256 pi)\n"
       "1D:     w = (1 - q/2)^5 (1 + 2.5q + 2q^2), sigma_1 = 3/4",
       {}},
      [](const Parameters&, const SceneConstants& c) {
        WendlandC4Kernel k;
        k.one_d = c.dimension == 1;
        return std::make_unique<RadialKernel<WendlandC4Kernel>>(k, c.dimension);
      });
}

}  // namespace flumen::kernels
