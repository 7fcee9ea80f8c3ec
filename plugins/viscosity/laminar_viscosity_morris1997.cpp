// Laminar viscosity of Morris, Fox & Zhu (1997), with no-slip dummy walls (Adami 2012).
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/no_slip_wall.hpp"
#include "flumen/parallel.hpp"
#include "viscosity.hpp"

namespace flumen {
namespace {

// Du_i/Dt += sum_j m_j (mu_i + mu_j)/(rho_i rho_j) (x_ij . grad_i W_ij)/(r_ij^2 + eta^2) u_ij
// with mu = rho nu and eta^2 = 0.01 h^2 (Morris, Fox & Zhu 1997, eq. 8; docs/physics/fluid.md 2.4);
// x_ij . grad_i W_ij = F_ij r_ij^2 <= 0 drives u_i toward u_j, pair by pair
// antisymmetric, so it conserves momentum. No-slip walls (the boundary component's "viscosity"): a
// wall particle w enters with the velocity 2 u_w - u~_w, u~_w = sum_f u_f W_wf / sum_f W_wf over
// fluid neighbours (Adami, Hu & Adams 2012, eqs. 22-23), which extends the fluid velocity
// antisymmetrically through the wall so that u = u_w on the wall surface; free slip:
// fluid pairs only. Time-step limit dt <= 0.125 h^2 / nu (Morris et al. 1997, eq. 23).
template <int D>
class LaminarViscosityMorris1997 final : public Component<D> {
 public:
  explicit LaminarViscosityMorris1997(const Parameters& p) : nu_(p.number("nu")), no_slip_(true) {}
  void setup(SetupContext<D>& s) override {
    // Its wall-pair terms do not yet write their reaction on rigid bodies' walls.
    if (s.fluid_force().active)
      throw InputError(
          "the scene has rigid bodies, whose fluid force this component does not "
          "yet give; use fluid.wcsph, which sums the same terms and gives it");
    no_slip_ = s.walls().viscous_wall_particles;  // the boundary component's decision
    h_ = s.constants().smoothing_length;
    if (no_slip_) {
      wall_velocity_ =
          s.particles().add_vector(s.instance_field("viscous_wall_velocity"), s.component_name());
      auto wall = s.add_stage({.name = "viscous_wall_velocity", .phase = Phase::state});
      u_ = wall.reads(field::velocity);
      kind_ = wall.reads(field::kind);
      uw_out_ = wall.writes(wall_velocity_);
      wall.run([this](StepContext<D>& c) { extrapolate(c); });
    }
    auto st = s.add_stage({.name = "laminar_viscosity", .phase = Phase::rates});
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    if (no_slip_) uw_ = st.reads(wall_velocity_);
    a_ = st.accumulates(field::acceleration, kFluid);
    st.run([this](StepContext<D>& c) { run(c); });
    s.add_time_step_limit("viscous diffusion",
                          [this](const ParticleStore<D>&) { return 0.125 * h_ * h_ / nu_; });
  }

 private:
  // 2 u_w - u~_w for every wall particle (u_w where it has no fluid neighbour).
  void extrapolate(StepContext<D>& c) const {
    no_slip_wall_velocity<D>(c.neighbours, c[kind_], c[u_], c[uw_out_]);
  }
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto a = c[a_];
    const auto& nl = c.neighbours;
    const auto uw = no_slip_ ? c[uw_] : std::span<const Vec<D>>();
    const double eta2 = 0.01 * h_ * h_;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        const bool wall = kind[j] != kFluid;
        if (wall && !no_slip_) continue;
        const double r2 = nl.displacement(x, i, k).squaredNorm();
        const double coef =
            m[j] * nu_ * (rho[i] + rho[j]) / (rho[i] * rho[j]) * kv.f(k) * r2 / (r2 + eta2);
        sum += coef * (u[i] - (wall ? uw[j] : u[j]));
      }
      a[i] += sum;
    });
  }
  double nu_;
  bool no_slip_;
  double h_ = 0;
  VectorField wall_velocity_;
  Reading<VectorField> x_, u_, uw_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  Writing<VectorField> uw_out_, a_;
};

}  // namespace

namespace viscosity {

void register_laminar(Registry& registry) {
  registry.add_component<LaminarViscosityMorris1997>(
      {"viscosity.laminar",
       "viscosity",
       "laminar (physical) viscosity, constant kinematic viscosity nu",
       "Morris, Fox & Zhu (1997) J. Comput. Phys. 136:214, eq. 8; Adami, Hu & Adams (2012) "
       "eqs. 22-23 for no-slip walls; docs/physics/fluid.md 2.4",
       "Du_i/Dt += sum_j m_j (mu_i + mu_j)/(rho_i rho_j) (x_ij . grad_i W_ij)/(r_ij^2 + 0.01 h^2) "
       "u_ij\n"
       "mu = rho nu; no-slip wall particle w: u = 2 u_w - sum_f u_f W_wf / sum_f W_wf\n"
       "dt <= 0.125 h^2 / nu",
       {number("nu", 1e-6, "m^2/s", "kinematic viscosity (water at 20 C: 1.0e-6)", 0, 1e3)},
       {{"walls", "",
         "the boundary component's \"viscosity\" (no_slip or free_slip) now decides "
         "this (docs/scene-format.md, \"Choosing a wall method\"); remove the key"}}});
}

}  // namespace viscosity
}  // namespace flumen
