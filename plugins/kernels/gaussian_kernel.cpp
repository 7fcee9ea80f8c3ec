// Gaussian kernel truncated at 3h, normalised in 1D, 2D and 3D (seed eq. 9, corrected).
#include <cmath>
#include <numbers>

#include "kernels.hpp"

namespace flumen::kernels {
namespace {

// w(q) = exp(-q^2) for q < 3. The seed's eq. (9) constant 1/sqrt(pi) is the 1D one
// (docs/physics/README.md, erratum 1); the n-D constant is pi^(-d/2), divided by the mass I_d kept
// inside q < 3 (renormalised), or with w shifted by exp(-9) so W(3h) = 0 (continuous).
// I_1 = erf 3, I_2 = 1 - e^-9, I_3 = erf 3 - (6/sqrt(pi)) e^-9 (docs/physics/kernels.md 1.2).
struct GaussianKernel {
  static constexpr double kSupport = 3.0;
  bool continuous = false;
  double sigma(int d) const {
    const double pi = std::numbers::pi, e9 = std::exp(-9.0);
    if (!continuous) {
      const double mass = d == 1   ? std::erf(3.0)
                          : d == 2 ? 1 - e9
                                   : std::erf(3.0) - 6 / std::sqrt(pi) * e9;
      return std::pow(pi, -0.5 * d) / mass;
    }
    // Integral of (exp(-q^2) - e^-9) over the ball q < 3, times the untruncated constant.
    const double mass = d == 1   ? std::erf(3.0) - 6 * e9 / std::sqrt(pi)
                        : d == 2 ? 1 - e9 - 9 * e9
                                 : std::erf(3.0) - 6 / std::sqrt(pi) * e9 - 36 / std::sqrt(pi) * e9;
    return std::pow(pi, -0.5 * d) / mass;
  }
  double w(double q) const {
    if (q >= 3) return 0;
    return std::exp(-q * q) - (continuous ? std::exp(-9.0) : 0.0);
  }
  double dw_over_q(double q) const { return q < 3 ? -2 * std::exp(-q * q) : 0; }
};

}  // namespace

void register_gaussian(Registry& registry) {
  registry.add_kernel(
      {"kernel.gaussian",
       "kernel",
       "Gaussian truncated at 3h and renormalised in 1D/2D/3D",
       "seed eq. (9) with the n-D constant pi^(-d/2) (docs/physics/kernels.md 1.2)",
       "W(r, h) = pi^(-d/2) / (I_d h^d) exp(-q^2), q = r/h < 3\n"
       "I_1 = erf 3, I_2 = 1 - exp(-9), I_3 = erf 3 - (6/sqrt(pi)) exp(-9)",
       {choice("variant", "renormalised", {"renormalised", "continuous"},
               "renormalised: sigma/I_d with a jump at 3h; continuous: exp(-q^2) - exp(-9)")}},
      [](const Parameters& p, const SceneConstants& c) {
        GaussianKernel k;
        k.continuous = p.string("variant") == "continuous";
        return std::make_unique<RadialKernel<GaussianKernel>>(k, c.dimension);
      });
}

}  // namespace flumen::kernels
