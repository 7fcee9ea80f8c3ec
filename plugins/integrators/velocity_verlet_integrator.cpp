// Velocity-Verlet (kick-drift-kick) integrator, one rate evaluation per step
// (docs/physics/integration.md 3.2).
#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"
#include "integrators.hpp"

namespace flumen {
namespace {

// Velocity Verlet in kick-drift-kick form, with one rate evaluation per step: the rates
// at the end of step n (F^n, D^n) start step n+1 (docs/physics/integration.md 3.2):
//   u^{n+1/2} = u^n + dt/2 F^n,  rho^{n+1/2} = rho^n + dt/2 D^n,  x^{n+1} = x^n + dt u^{n+1/2};
//   rates at (x^{n+1}, u^{n+1/2}, rho^{n+1/2}) and t^{n+1}:
//   u^{n+1} = u^{n+1/2} + dt/2 F^{n+1},  rho^{n+1} = rho^{n+1/2} + dt/2 D^{n+1}.
// The velocity-dependent terms (viscosity) see u^{n+1/2}, as in SPHinXsys and in the
// Verlet scheme of DualSPHysics. Fluid particles get all three updates, walls only the
// density. The first step evaluates the rates of the initial state once more.
template <int D>
class VelocityVerletIntegrator final : public Component<D> {
 public:
  explicit VelocityVerletIntegrator(const Parameters& p)
      : cfl_(p.number("cfl")),
        fixed_dt_(p.number("fixed_time_step")),
        predict_(p.boolean("predict")) {}
  void setup(SetupContext<D>& s) override {
    auto& P = s.particles();
    u_half_ = P.add_vector("velocity_half", s.component_name());
    rho_half_ = P.add_scalar("density_half", s.component_name());
    s.set_integrator([this](IntegratorContext<D>& c) { return advance(c); });
  }

 private:
  double advance(IntegratorContext<D>& c) {
    auto& P = c.particles;
    if (first_) c.evaluate_rates(c.time), first_ = false;
    const double dt = fixed_dt_ > 0 ? fixed_dt_ : cfl_ * c.time_step();
    const double half = 0.5 * dt;
    auto x = P.position();
    auto u = P.velocity();
    auto rho = P.density();
    auto uh = P.vector(u_half_);
    auto rh = P.scalar(rho_half_);
    const auto a = P.acceleration();
    const auto drho = P.density_rate();
    const auto kind = P.kind();
    // Kick and drift; with `predict`, the rates are evaluated at the state predicted for
    // the step's end (u, rho advanced by a second half kick with the old rates).
    const double ahead = predict_ ? half : 0.0;
    for_each_particle(P.size(), [&](std::size_t i) {
      rh[i] = rho[i] + half * drho[i];
      rho[i] = rh[i] + ahead * drho[i];
      if (kind[i] != kFluid) return;
      uh[i] = u[i] + half * a[i];
      x[i] += dt * uh[i];
      u[i] = uh[i] + ahead * a[i];
    });
    c.evaluate_rates(c.time + dt);
    for_each_particle(P.size(), [&](std::size_t i) {
      rho[i] = rh[i] + half * drho[i];
      if (kind[i] == kFluid) u[i] = uh[i] + half * a[i];
    });
    return dt;
  }
  double cfl_, fixed_dt_;
  bool predict_;
  bool first_ = true;
  VectorField u_half_;
  ScalarField rho_half_;
};

}  // namespace

void integrators::register_velocity_verlet(Registry& registry) {
  registry.add_component<VelocityVerletIntegrator>(
      {"integrator.velocity_verlet",
       "integrator",
       "velocity Verlet (kick-drift-kick), one rate evaluation per step, second order",
       "Verlet (1967); Swope et al. (1982); SPHinXsys, DualSPHysics Verlet; "
       "docs/physics/integration.md 3.2",
       "u^(n+1/2) = u^n + dt/2 F^n,  rho^(n+1/2) = rho^n + dt/2 D^n,  x^(n+1) = x^n + dt "
       "u^(n+1/2)\n"
       "F^(n+1), D^(n+1) at (x^(n+1), u^(n+1/2), rho^(n+1/2)):  u^(n+1) = u^(n+1/2) + dt/2 "
       "F^(n+1),  rho^(n+1) = rho^(n+1/2) + dt/2 D^(n+1)\n"
       "dt = CFL min(limits), as integrator.symplectic",
       {number("cfl", 0.2, "-", "Courant number applied to the time-step limits", 0.01, 1.0),
        number("fixed_time_step", 0, "s", "use this dt instead of the variable one (0: variable)",
               0, 10),
        boolean("predict", false,
                "evaluate the rates at the velocity and density predicted for the step's end "
                "(a second half kick with the old rates) instead of the half-step ones")}});
}

}  // namespace flumen
