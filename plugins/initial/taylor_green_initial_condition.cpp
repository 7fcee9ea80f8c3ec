// Taylor-Green vortex initial condition on a periodic square (Taylor & Green 1937).
#include <cmath>
#include <numbers>

#include "flumen/error.hpp"
#include "initial.hpp"

namespace flumen {
namespace {

// At t = 0, for the fluid particles (2D, wavelength L, speed U, k = 2 pi / L):
//   u = U sin(k x) cos(k y),  v = -U cos(k x) sin(k y),
//   p = p(rho0) + rho0 U^2/4 [cos(2 k x) + cos(2 k y)],  rho = EOS^-1(p),
// the exact Navier-Stokes solution whose velocity decays as exp(-2 nu k^2 t), i.e. the
// kinetic energy as exp(-16 pi^2 nu t / L^2). Runs once, in setup.
template <int D>
class TaylorGreenInitialCondition final : public Component<D> {
 public:
  explicit TaylorGreenInitialCondition(const Parameters& p)
      : speed_(p.number("speed")), wavelength_(p.number("wavelength")) {}
  void setup(SetupContext<D>& s) override {
    if (D != 2) throw InputError("initial.taylor_green is a 2D flow; the scene is 3D");
    auto& P = s.particles();
    const auto x = P.position();
    auto u = P.velocity();
    auto rho = P.density();
    auto p = P.pressure();
    const auto kind = P.kind();
    const double k = 2 * std::numbers::pi / wavelength_, rho0 = s.constants().density;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (kind[i] != kFluid) continue;
      const double X = x[i][0], Y = x[i][1];
      u[i][0] = speed_ * std::sin(k * X) * std::cos(k * Y);
      u[i][1] = -speed_ * std::cos(k * X) * std::sin(k * Y);
      // Relative to the pressure at rho0 (the background pressure of the EOS).
      p[i] = s.eos().pressure_of(rho0) +
             0.25 * rho0 * speed_ * speed_ * (std::cos(2 * k * X) + std::cos(2 * k * Y));
      rho[i] = s.eos().density_of(p[i]);
    }
  }

 private:
  double speed_, wavelength_;
};

}  // namespace

namespace initial {

void register_taylor_green(Registry& registry) {
  registry.add_component<TaylorGreenInitialCondition>(
      {"initial.taylor_green",
       "initial",
       "Taylor-Green vortex velocity and pressure for the fluid at t = 0 (2D)",
       "Taylor & Green (1937) Proc. R. Soc. A 158:499; docs/physics/diagnostics.md 9.2",
       "u = U sin(k x) cos(k y),  v = -U cos(k x) sin(k y),  k = 2 pi / L\n"
       "p = p(rho0) + rho0 U^2/4 [cos(2kx) + cos(2ky)],  rho = EOS^-1(p)\n"
       "kinetic energy decays as exp(-16 pi^2 nu t / L^2)",
       {number("speed", 1, "m/s", "velocity amplitude U", 0, 1e4),
        number("wavelength", 1, "m", "wavelength L of the vortex pattern (the period of the box)",
               1e-9, 1e6)}});
}

}  // namespace initial
}  // namespace flumen
