// Symplectic position-Verlet integrator (DualSPHysics "Symplectic";
// docs/physics/integration.md 3.1).
#include <cmath>

#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"
#include "integrators.hpp"

namespace flumen {
namespace {

// Predictor with the rates of step n:
//   x^{n+1/2} = x^n + dt/2 u^n, u^{n+1/2} = u^n + dt/2 F^n, rho^{n+1/2} = rho^n + dt/2 D^n;
// corrector with the rates at n+1/2:
//   u^{n+1} = u^n + dt F^{n+1/2}, x^{n+1} = x^n + dt/2 (u^n + u^{n+1}),
//   rho^{n+1} = rho^n (2 - eps)/(2 + eps), eps = -(D^{n+1/2}/rho^{n+1/2}) dt.
// Fluid particles get all three updates, walls only the density; the integrands
// (rigid bodies) the same drifts and kicks as the fluid's positions and velocities. dt = CFL x the
// core's limits (Monaghan & Kos 1999), evaluated after the rates of step n.
template <int D>
class SymplecticIntegrator final : public Component<D> {
 public:
  explicit SymplecticIntegrator(const Parameters& p)
      : cfl_(p.number("cfl")), fixed_dt_(p.number("fixed_time_step")) {}
  void setup(SetupContext<D>& s) override {
    auto& P = s.particles();
    x0_ = P.add_vector("position_n", s.component_name());
    u0_ = P.add_vector("velocity_n", s.component_name());
    rho0_ = P.add_scalar("density_n", s.component_name());
    s.set_integrator([this](IntegratorContext<D>& c) { return advance(c); });
  }

 private:
  double advance(IntegratorContext<D>& c) {
    auto& P = c.particles;
    c.evaluate_rates(c.time);
    const double dt = fixed_dt_ > 0 ? fixed_dt_ : cfl_ * c.time_step();
    auto x = P.position();
    auto u = P.velocity();
    auto rho = P.density();
    const auto a = P.acceleration();
    const auto drho = P.density_rate();
    const auto kind = P.kind();
    auto x0 = P.vector(x0_);
    auto u0 = P.vector(u0_);
    auto r0 = P.scalar(rho0_);
    const double half = 0.5 * dt;
    for_each_particle(P.size(), [&](std::size_t i) {
      r0[i] = rho[i];
      rho[i] += half * drho[i];
      if (kind[i] != kFluid) return;
      x0[i] = x[i];
      u0[i] = u[i];
      x[i] += half * u[i];
      u[i] += half * a[i];
    });
    // The rigid bodies the same way: X^(n+1/2) = X^n + dt/2 V^n, V^(n+1/2) = V^n + dt/2 A^n.
    c.save_integrands();
    c.drift_integrands(half);
    c.kick_integrands(half);
    c.evaluate_rates(c.time + half);
    for_each_particle(P.size(), [&](std::size_t i) {
      const double eps = -drho[i] / rho[i] * dt;
      rho[i] = r0[i] * (2 - eps) / (2 + eps);
      if (kind[i] != kFluid) return;
      u[i] = u0[i] + dt * a[i];
      x[i] = x0[i] + half * (u0[i] + u[i]);
    });
    // V^(n+1) = V^n + dt A^(n+1/2), X^(n+1) = X^n + dt/2 V^n + dt/2 V^(n+1).
    c.restore_integrands();
    c.drift_integrands(half);
    c.kick_integrands(dt);
    c.drift_integrands(half);
    return dt;
  }
  double cfl_, fixed_dt_;
  VectorField x0_, u0_;
  ScalarField rho0_;
};

}  // namespace

void integrators::register_symplectic(Registry& registry) {
  registry.add_component<SymplecticIntegrator>(
      {"integrator.symplectic",
       "integrator",
       "symplectic position-Verlet, two rate evaluations per step, second order",
       "Leimkuhler et al. (1996); DualSPHysics Symplectic (Crespo et al. 2015); "
       "docs/physics/integration.md 3.1",
       "x^(n+1/2) = x^n + dt/2 u^n,  u^(n+1/2) = u^n + dt/2 F^n,  rho^(n+1/2) = rho^n + dt/2 D^n\n"
       "u^(n+1) = u^n + dt F^(n+1/2),  x^(n+1) = x^n + dt/2 (u^n + u^(n+1))\n"
       "rho^(n+1) = rho^n (2 - eps)/(2 + eps),  eps = -dt D^(n+1/2)/rho^(n+1/2)\n"
       "dt = CFL min(h / max(c0, 10 max|u_i|), sqrt(h / max|a_i|), limits of the components)",
       {number("cfl", 0.2, "-", "Courant number applied to the time-step limits", 0.01, 1.0),
        number("fixed_time_step", 0, "s", "use this dt instead of the variable one (0: variable)",
               0, 10)}});
}

}  // namespace flumen
