// Tait (Cole) equation of state (seed eq. 34 with K = 1 and p0 = B; docs/physics/fluid.md 2.5).
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/log.hpp"
#include "flumen/registry.hpp"

namespace flumen {
namespace {

// p = B [(rho/rho0)^gamma - 1] + p_b with B = c0^2 rho0 / gamma; c = c0 (rho/rho0)^((gamma-1)/2).
// c0 follows seed eq. (35), Ma <= 0.1: c0 >= 10 max(u_max, sqrt(g H)).
class TaitEquationOfState final : public EquationOfState {
 public:
  TaitEquationOfState(const Parameters& p, const SceneConstants& c)
      : rho0_(c.density), gamma_(p.number("gamma")), pb_(p.number("background_pressure")) {
    const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] +
                               c.gravity[2] * c.gravity[2]);
    const double needed = 10 * std::max(c.expected_speed, std::sqrt(g * c.fluid_height));
    c0_ = p.number("sound_speed") > 0 ? p.number("sound_speed")
                                      : p.number("mach_factor") / 10 * needed;
    if (!(c0_ > 0))
      throw InputError(
          "/sound_speed: cannot choose c0 automatically (no gravity, depth or expected "
          "speed); set sound_speed");
    if (c0_ < needed * (1 - 1e-9))
      log_warning("eos.tait: sound speed c0 = " + std::to_string(c0_) +
                  " m/s is below 10 max(u_max, sqrt(g H)) = " + std::to_string(needed) +
                  " m/s (seed eq. 35): Mach number above 0.1, density errors above 1 %");
    b_ = c0_ * c0_ * rho0_ / gamma_;
  }
  void pressure(std::span<const double> rho, std::span<double> p) const override {
    // The two exponents in use (1 and 7) as products: pow() cost 6 % of a dam break.
    const double inv_rho0 = 1 / rho0_;
    if (gamma_ == 1) {
      for (std::size_t i = 0; i < rho.size(); ++i) p[i] = b_ * (rho[i] * inv_rho0 - 1) + pb_;
    } else if (gamma_ == 7) {
      for (std::size_t i = 0; i < rho.size(); ++i)
        p[i] = b_ * (power7(rho[i] * inv_rho0) - 1) + pb_;
    } else {
      for (std::size_t i = 0; i < rho.size(); ++i)
        p[i] = b_ * (std::pow(rho[i] * inv_rho0, gamma_) - 1) + pb_;
    }
  }
  double pressure_of(double rho) const override {
    const double r = rho / rho0_;
    const double rg = gamma_ == 1 ? r : (gamma_ == 7 ? power7(r) : std::pow(r, gamma_));
    return b_ * (rg - 1) + pb_;
  }
  // Inverse: rho = rho0 [(p - p_b)/B + 1]^(1/gamma).
  double density_of(double p) const override {
    const double r = std::max((p - pb_) / b_ + 1, 0.0);
    return rho0_ * (gamma_ == 1 ? r : std::pow(r, 1 / gamma_));
  }
  double sound_speed(double rho) const override {
    return gamma_ == 1 ? c0_ : c0_ * std::pow(rho / rho0_, 0.5 * (gamma_ - 1));
  }
  double reference_sound_speed() const override { return c0_; }
  double reference_density() const override { return rho0_; }
  // e(rho) = (B/rho0)[(rho/rho0)^(gamma-1)/(gamma-1) + rho0/rho] - (B/rho0) gamma/(gamma-1)
  //          + p_b (1/rho0 - 1/rho)   (docs/physics/diagnostics.md 9.4; de/drho = p/rho^2).
  double elastic_energy(double rho) const override {
    return b_ / rho0_ * (std::pow(rho / rho0_, gamma_ - 1) / (gamma_ - 1) + rho0_ / rho) -
           b_ / rho0_ * gamma_ / (gamma_ - 1) + pb_ * (1 / rho0_ - 1 / rho);
  }

 private:
  static double power7(double r) {
    const double r2 = r * r;
    return r2 * r2 * r2 * r;
  }
  double rho0_, gamma_, pb_, c0_ = 0, b_ = 0;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_eos, registry) {
  using namespace flumen;
  registry.add_equation_of_state(
      {"eos.tait",
       "eos",
       "Tait/Cole equation of state, B = c0^2 rho0 / gamma",
       "seed eqs. (34)-(35); Monaghan (1994) J. Comput. Phys. 110:399; Batchelor (1967)",
       "p = B [(rho/rho0)^gamma - 1] + p_b,  B = c0^2 rho0 / gamma\n"
       "c = c0 (rho/rho0)^((gamma - 1)/2),  c0 >= 10 max(u_max, sqrt(g H)) (Ma <= 0.1)",
       {number("sound_speed", 0, "m/s",
               "reference sound speed c0; 0: 10 max(u_max, sqrt(g H)) x mach_factor/10", 0, 1e5),
        number("mach_factor", 10, "-",
               "c0 / max(u_max, sqrt(g H)) when sound_speed is 0 (10 gives Ma = 0.1)", 1, 100),
        number("gamma", 7, "-", "polytropic exponent", 1, 10),
        number("background_pressure", 0, "Pa", "constant p_b added to the pressure", 0, 1e9)}},
      [](const Parameters& p, const SceneConstants& c) {
        return std::make_unique<TaitEquationOfState>(p, c);
      });
}
