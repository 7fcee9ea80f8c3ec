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
// density; the integrands (rigid bodies) the same kicks and drifts. The first step evaluates the
// rates of the initial state once more.
template <int D>
class VelocityVerletIntegrator final : public Component<D> {
 public:
  explicit VelocityVerletIntegrator(const Parameters& p)
      : cfl_(p.number("cfl")),
        fixed_dt_(p.number("fixed_time_step")),
        advection_cfl_(p.number("advection_cfl")),
        max_substeps_(static_cast<int>(p.integer("max_substeps"))),
        predict_(p.boolean("predict")),
        staggered_(p.string("scheme") == "staggered") {}
  void setup(SetupContext<D>& s) override {
    auto& P = s.particles();
    u_half_ = P.add_vector("velocity_half", s.component_name());
    rho_half_ = P.add_scalar("density_half", s.component_name());
    if (predict_) {
      u_ahead_ = P.add_vector("velocity_predicted", s.component_name());
      rho_ahead_ = P.add_scalar("density_predicted", s.component_name());
    }
    s.set_integrator([this](IntegratorContext<D>& c) { return advance(c); });
  }

  void save_state(ComponentState& state) const override { state.put("first", first_); }
  void restore_state(const ComponentState& state) override { first_ = state.number("first") != 0; }

 private:
  double advance(IntegratorContext<D>& c) {
    if (first_) c.evaluate_rates(c.time), first_ = false;
    if (advection_cfl_ <= 0) return step(c, c.time, time_step(c), false);
    // Dual time stepping (Zhang, Rezavand & Hu 2020, J. Comput. Phys. 404:109135, as in
    // SPHinXsys; docs/physics/integration.md 3.3): one advection step Dt = CFL_adv h / max(|u|max,
    // sqrt(h |a|max)), whose first sub-step renews the neighbour list and kernel values and whose
    // further acoustic sub-steps keep them. Over Dt no particle moves more than about CFL_adv h.
    double dt_ac = time_step(c);  // of the first sub-step, which also bounds Dt
    const double Dt = advection_step(c, dt_ac);
    double tau = 0;
    while (tau < Dt * (1 - 1e-12)) {
      if (tau > 0) dt_ac = time_step(c);
      tau += step(c, c.time + tau, std::min(dt_ac, Dt - tau), tau > 0);
    }
    return tau;
  }
  double time_step(IntegratorContext<D>& c) const {
    return fixed_dt_ > 0 ? fixed_dt_ : cfl_ * c.time_step();
  }
  double advection_step(IntegratorContext<D>& c, double dt_ac) const {
    const auto& P = c.particles;
    const auto u = P.velocity();
    const auto a = P.acceleration();
    const auto kind = P.kind();
    const double h = c.constants.smoothing_length;
    // sqrt(h |a|) keeps Dt short where particles are thrown about: with |u|max alone a
    // free-slip sloshing tank lost a particle through the wall (docs/performance.md).
    const double v2 = reduce_max(P.size(), 0.0, [&](std::size_t i) {
      return kind[i] == kFluid ? std::max(u[i].squaredNorm(), h * a[i].norm()) : 0.0;
    });
    // At rest, and while the fluid starts to move, max_substeps acoustic steps bound it.
    if (v2 <= 0) return max_substeps_ * dt_ac;
    return std::min(advection_cfl_ * h / std::sqrt(v2), max_substeps_ * dt_ac);
  }
  double step(IntegratorContext<D>& c, double time, double dt, bool keep) {
    return staggered_ ? staggered_step(c, time, dt, keep) : sub_step(c, time, dt, keep);
  }
  // SPHinXsys's acoustic step (Zhang, Rezavand & Hu 2020, sect. 3): the density and the
  // position are advanced half a step, the acceleration evaluated there, the velocity
  // advanced a whole step and the position the second half, then the density rate is
  // evaluated with the new velocity for the density's second half step:
  //   rho^(n+1/2) = rho^n + dt/2 D^n,  x^(n+1/2) = x^n + dt/2 u^n,
  //   u^(n+1) = u^n + dt F(x^(n+1/2), rho^(n+1/2), u^n),  x^(n+1) = x^(n+1/2) + dt/2 u^(n+1),
  //   rho^(n+1) = rho^(n+1/2) + dt/2 D(x^(n+1), rho^(n+1/2), u^(n+1)).
  // The velocity and density are updated one after the other, as the two fields of the
  // acoustic wave equation in a symplectic scheme. Two evaluations per step, each asking
  // only for its rate (StepContext::terms); the second keeps the neighbour data of the
  // first under dual time stepping.
  double staggered_step(IntegratorContext<D>& c, double time, double dt, bool keep) {
    auto& P = c.particles;
    const double half = 0.5 * dt;
    auto x = P.position();
    auto u = P.velocity();
    auto rho = P.density();
    auto saved = P.vector(u_half_);  // the acceleration of the first half, kept
    const auto a = P.acceleration();
    const auto drho = P.density_rate();
    const auto kind = P.kind();
    for_each_particle(P.size(), [&](std::size_t i) {
      rho[i] += half * drho[i];
      if (kind[i] == kFluid) x[i] += half * u[i];
    });
    c.drift_integrands(half);
    c.evaluate_rates_as(time + half, keep, RateTerms::acceleration);
    c.kick_integrands(dt);
    c.drift_integrands(half);
    for_each_particle(P.size(), [&](std::size_t i) {
      saved[i] = a[i];
      if (kind[i] != kFluid) return;
      u[i] += dt * a[i];
      x[i] += half * u[i];
    });
    c.evaluate_rates_as(time + dt, advection_cfl_ > 0, RateTerms::density_rate);
    auto a_out = P.acceleration();
    for_each_particle(P.size(), [&](std::size_t i) {
      rho[i] += half * drho[i];
      a_out[i] = saved[i];  // for the time-step limits and the observers
    });
    return dt;
  }
  double sub_step(IntegratorContext<D>& c, double time, double dt, bool frozen) {
    auto& P = c.particles;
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
    auto up = predict_ ? P.vector(u_ahead_) : uh;
    auto rp = predict_ ? P.scalar(rho_ahead_) : rh;
    for_each_particle(P.size(), [&](std::size_t i) {
      rh[i] = rho[i] + half * drho[i];
      rho[i] = rp[i] = rh[i] + ahead * drho[i];
      if (kind[i] != kFluid) return;
      uh[i] = u[i] + half * a[i];
      x[i] += dt * uh[i];
      u[i] = up[i] = uh[i] + ahead * a[i];
    });
    // The rigid bodies: V^(n+1/2) = V^n + dt/2 A^n, X^(n+1) = X^n + dt V^(n+1/2), and after
    // the evaluation V^(n+1) = V^(n+1/2) + dt/2 A^(n+1) (without `predict`'s look-ahead).
    c.kick_integrands(half);
    c.drift_integrands(dt);
    c.evaluate_rates_as(time + dt, frozen, RateTerms::all);
    c.kick_integrands(half);
    // What the state phase changed during the evaluation (a Shepard filter, a wall
    // density clamp or extrapolation) is kept: the second half kick is added to it. The
    // difference is exactly zero where nothing changed, so those values are as before.
    for_each_particle(P.size(), [&](std::size_t i) {
      rho[i] = rh[i] + half * drho[i] + (rho[i] - rp[i]);
      if (kind[i] == kFluid) u[i] = uh[i] + half * a[i] + (u[i] - up[i]);
    });
    return dt;
  }
  double cfl_, fixed_dt_, advection_cfl_;
  int max_substeps_;
  bool predict_, staggered_;
  bool first_ = true;
  VectorField u_half_, u_ahead_;
  ScalarField rho_half_, rho_ahead_;
};

}  // namespace

void integrators::register_velocity_verlet(Registry& registry) {
  registry.add_component<VelocityVerletIntegrator>(
      {"integrator.velocity_verlet",
       "integrator",
       "velocity Verlet (kick-drift-kick), one rate evaluation per step, second order",
       "Verlet (1967); Swope et al. (1982); SPHinXsys, DualSPHysics Verlet; "
       "Zhang, Rezavand & Hu (2020) J. Comput. Phys. 404:109135; "
       "docs/physics/integration.md 3.2, docs/physics/integration.md 3.3",
       "u^(n+1/2) = u^n + dt/2 F^n,  rho^(n+1/2) = rho^n + dt/2 D^n,  x^(n+1) = x^n + dt "
       "u^(n+1/2)\n"
       "F^(n+1), D^(n+1) at (x^(n+1), u^(n+1/2), rho^(n+1/2)):  u^(n+1) = u^(n+1/2) + dt/2 "
       "F^(n+1),  rho^(n+1) = rho^(n+1/2) + dt/2 D^(n+1)\n"
       "dt = CFL min(limits), as integrator.symplectic\n"
       "advection_cfl > 0: Dt = CFL_adv h / max(|u|max, sqrt(h |a|max)) (at most max_substeps dt), "
       "the neighbour list and kernel values renewed at its first sub-step only (Zhang, "
       "Rezavand & Hu 2020)",
       {number("cfl", 0.2, "-", "Courant number applied to the time-step limits", 0.01, 1.0),
        number("fixed_time_step", 0, "s", "use this dt instead of the variable one (0: variable)",
               0, 10),
        boolean("predict", false,
                "evaluate the rates at the velocity and density predicted for the step's end "
                "(a second half kick with the old rates) instead of the half-step ones"),
        number("advection_cfl", 0, "-",
               "dual time stepping: advection step CFL_adv h / max(|u|max, sqrt(h |a|max)), "
               "the neighbour list and kernel values renewed once per advection step and kept "
               "over its acoustic sub-steps (0: off; SPHinXsys uses 0.25)",
               0, 1.0),
        choice("scheme", "kick_drift_kick", {"kick_drift_kick", "staggered"},
               "kick_drift_kick: one evaluation per step (predict applies); staggered: "
               "SPHinXsys's acoustic step, the acceleration at the half step, then the "
               "density rate with the new velocity (two evaluations, each for one rate)"),
        integer("max_substeps", 20,
                "dual time stepping: at most this many acoustic sub-steps per advection step", 1,
                1000)}});
}

}  // namespace flumen
