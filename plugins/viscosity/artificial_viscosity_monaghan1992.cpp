// Monaghan artificial viscosity (seed eq. 33; Monaghan 1992).
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"
#include "viscosity.hpp"

namespace flumen {
namespace {

// Du_i/Dt += -sum_j m_j Pi_ij grad_i W_ij with, for u_ij.x_ij < 0,
// Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij, mu_ij = h u_ij.x_ij/(r_ij^2 + 0.01 h^2),
// c_ij = c0 (as DualSPHysics) and rho_ij = (rho_i + rho_j)/2 (seed eq. 33;
// docs/physics/fluid.md 2.3). With walls = free_slip, wall neighbours are skipped (no wall
// friction). Also limits dt <= h / (c0 + h max|u_ij.x_ij|/(r^2 + eta^2)) (Monaghan & Kos 1999).
// Reads position, velocity, density, mass; accumulates acceleration; writes viscous_rate.
template <int D>
class ArtificialViscosityMonaghan1992 final : public Component<D> {
 public:
  explicit ArtificialViscosityMonaghan1992(const Parameters& p)
      : alpha_(p.number("alpha")), beta_(p.number("beta")), walls_(true) {}
  void setup(SetupContext<D>& s) override {
    // Its wall-pair terms do not yet write their reaction on rigid bodies' walls.
    if (s.fluid_force().active)
      throw InputError(
          "the scene has rigid bodies, whose fluid force this component does not "
          "yet give; use fluid.wcsph, which sums the same terms and gives it");
    walls_ = s.walls().viscous_wall_particles;  // no-slip with the wall particles or not
    h_ = s.constants().smoothing_length;
    c0_ = s.eos().reference_sound_speed();
    rate_ = s.particles().add_scalar(s.instance_field("viscous_rate"), s.component_name());
    auto st = s.add_stage({.name = "artificial_viscosity", .phase = Phase::rates});
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    rate_out_ = st.writes(rate_);
    a_ = st.accumulates(field::acceleration);
    st.run([this](StepContext<D>& c) { run(c); });
    s.add_time_step_limit("viscous-acoustic", [this](const ParticleStore<D>& P) {
      const auto r = P.scalar(rate_);
      const double mu = reduce_max(r.size(), 0.0, [&](std::size_t i) { return r[i]; });
      return h_ / (c0_ + h_ * mu);
    });
  }

 private:
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto a = c[a_];
    const auto rate = c[rate_out_];
    const auto& nl = c.neighbours;
    const double eta2 = 0.01 * h_ * h_;
    for_each_particle(c.size(), [&](std::size_t i) {
      rate[i] = 0;
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      double max_rate = 0;
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (!walls_ && kind[j] != kFluid) continue;
        const Vec<D> xij = nl.displacement(x, i, k);
        const double ux = (u[i] - u[j]).dot(xij);
        const double s = ux / (xij.squaredNorm() + eta2);
        max_rate = std::max(max_rate, std::abs(s));
        if (ux >= 0) continue;
        const double mu = h_ * s;
        const double pi_ij = (-alpha_ * c0_ * mu + beta_ * mu * mu) / (0.5 * (rho[i] + rho[j]));
        sum += (m[j] * pi_ij * kv.f(k)) * xij;
      }
      a[i] -= sum;
      rate[i] = max_rate;
    });
  }
  double alpha_, beta_;
  bool walls_;
  double h_ = 0, c0_ = 0;
  ScalarField rate_;
  Reading<VectorField> x_, u_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> rate_out_;
  Writing<VectorField> a_;
};

}  // namespace
}  // namespace flumen

namespace flumen::viscosity {

void register_artificial(Registry& registry) {
  registry.add_component<ArtificialViscosityMonaghan1992>(
      {"viscosity.artificial",
       "viscosity",
       "Monaghan artificial viscosity (alpha, beta)",
       "seed eq. (33); Monaghan (1992) Annu. Rev. Astron. Astrophys. 30:543",
       "Du_i/Dt += -sum_j m_j Pi_ij grad_i W_ij\n"
       "Pi_ij = (-alpha c0 mu_ij + beta mu_ij^2) / rho_ij for u_ij . x_ij < 0, else 0\n"
       "mu_ij = h u_ij . x_ij / (r_ij^2 + 0.01 h^2),  rho_ij = (rho_i + rho_j)/2",
       {number("alpha", 0.1, "-", "linear coefficient: 0.01 for waves, up to 0.1 for dam breaks", 0,
               1),
        number("beta", 0, "-", "quadratic coefficient (0 for free-surface water)", 0, 2)},
       {{"walls", "",
         "the boundary component's \"viscosity\" (no_slip or free_slip) now decides "
         "this (docs/scene-format.md, \"Choosing a wall method\"); remove the key"}}});
}

}  // namespace flumen::viscosity
