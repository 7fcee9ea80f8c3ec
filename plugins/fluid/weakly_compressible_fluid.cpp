// The weakly compressible fluid in one pass over the neighbours: continuity, pressure
// gradient, artificial and laminar viscosity and density diffusion (docs/physics/fluid.md 2.12).
#include <cmath>
#include <type_traits>
#include <vector>

#include "fluid_components.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/no_slip_wall.hpp"
#include "flumen/parallel.hpp"

namespace flumen::fluid {
namespace {

// The terms of fluid.continuity, fluid.momentum, viscosity.artificial, viscosity.laminar
// and diffusion.density with the same options, summed in one loop, so that each pair is
// loaded once and shares r_ij^2 + 0.01 h^2, V_j = m_j/rho_j and p_j/rho_j^2:
//   D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij                                 (seed eq. 31)
//              + 2 delta h c0 sum_j psi_ij (x_ji . grad_i W_ij)/(r_ij^2 + eta^2) V_j
//   Du_i/Dt    = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij  (seed eqs. 32-33)
//              + nu sum_j (V_j + m_j/rho_i) (x_ij . grad_i W_ij)/(r_ij^2 + eta^2) u_ij
// the last the laminar term of Morris, Fox & Zhu (1997, eq. 8) with mu = rho nu, so that
// m_j (mu_i + mu_j)/(rho_i rho_j) = nu (V_j + m_j/rho_i). The walls enter as in the
// separate components (the boundary component's decision); with no-slip wall particles
// the laminar term takes a wall particle's velocity as 2 u_w - u~_w (Adami, Hu & Adams
// 2012, eqs. 22-23), as viscosity.laminar.
// alpha = beta = 0 leaves out the viscosity and delta = 0 the diffusion: the loop is then
// compiled without them. pressure_form riemann replaces the central pressure and
// continuity terms by those of a Riemann solver (eight instances per dimension).
template <int D>
class WeaklyCompressibleFluid final : public Component<D> {
 public:
  explicit WeaklyCompressibleFluid(const Parameters& p)
      : volume_continuity_(p.string("continuity_form") == "volume"),
        density_product_(p.string("momentum_form") == "density_product"),
        hydrostatic_(p.string("diffusion_form") == "fourtakas"),
        riemann_(p.string("pressure_form") == "riemann"),
        alpha_(p.number("alpha")),
        beta_(p.number("beta")),
        delta_(p.number("delta")),
        nu_(p.number("nu")) {}
  void setup(SetupContext<D>& s) override {
    const auto& k = s.constants();
    h_ = k.smoothing_length;
    c0_ = s.eos().reference_sound_speed();
    hydro_ = hydrostatic_ ? -k.density * k.gravity[D - 1] / (c0_ * c0_) : 0.0;
    rho0c0_ = k.density * c0_;
    inv_rho0_ = 1 / k.density;
    rho0g_ = -k.density * k.gravity[D - 1];
    exclude_walls_ = !s.walls().particles_in_sums;
    viscous_walls_ = s.walls().viscous_wall_particles;
    viscosity_ = alpha_ > 0 || beta_ > 0;
    laminar_ = nu_ > 0;
    // Phases of several rest densities (a sediment under water): only the forms in which a
    // neighbour enters by its volume m_j/rho_j are consistent across the interface
    // (Colagrossi & Landrini 2003), and the diffusion acts within a phase (Fourtakas &
    // Rogers 2016): rho_j - rho_i across it is the jump of rest density, not noise.
    const bool phases = s.particles().provided("rest_density");
    if (phases && (!volume_continuity_ || !density_product_ || riemann_))
      throw InputError(
          "the scene has fluids of several rest densities (a sediment phase); set "
          "\"continuity_form\": \"volume\", \"momentum_form\": \"density_product\" and "
          "\"pressure_form\": \"central\", the forms that take a neighbour by its volume "
          "m_j/rho_j (docs/physics/sediment.md 8.1)");
    if (laminar_ && viscous_walls_) {
      // 2 u_w - u~_w of every wall particle, before the rates (as viscosity.laminar).
      wall_velocity_ =
          s.particles().add_vector(s.instance_field("viscous_wall_velocity"), s.component_name());
      auto wall = s.add_stage({.name = "viscous_wall_velocity", .phase = Phase::state});
      wall_u_ = wall.reads(field::velocity);
      wall_kind_ = wall.reads(field::kind);
      uw_out_ = wall.writes(wall_velocity_);
      wall.run([this](StepContext<D>& c) {
        no_slip_wall_velocity<D>(c.neighbours, c[wall_kind_], c[wall_u_], c[uw_out_]);
      });
    }
    auto st = s.add_stage({.name = "weakly_compressible_fluid", .phase = Phase::rates});
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    p_ = st.reads(field::pressure);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    a_ = st.accumulates(field::acceleration);
    drho_ = st.accumulates(field::density_rate);
    if (laminar_ && viscous_walls_) uw_ = st.reads(wall_velocity_);
    if (laminar_)
      // Morris, Fox & Zhu (1997), eq. 23, as viscosity.laminar.
      s.add_time_step_limit("viscous diffusion",
                            [this](const ParticleStore<D>&) { return 0.125 * h_ * h_ / nu_; });
    if (phases) {
      phases_ = true;
      rest_ = st.reads(s.particles().find_scalar("rest_density"));
    }
    if (viscosity_) {
      rate_ = s.particles().add_scalar(s.instance_field("viscous_rate"), s.component_name());
      rate_out_ = st.writes(rate_);
      // dt <= h / (c0 + h max|u_ij.x_ij|/(r^2 + eta^2)) (Monaghan & Kos 1999), as
      // viscosity.artificial.
      s.add_time_step_limit("viscous-acoustic", [this](const ParticleStore<D>& P) {
        const auto r = P.scalar(rate_);
        const double mu = reduce_max(r.size(), 0.0, [&](std::size_t i) { return r[i]; });
        return h_ / (c0_ + h_ * mu);
      });
    }
    // Rigid bodies: the force on every wall particle, the reaction of the pair terms
    // (docs/physics/coupling.md 7.1); a wall row holds only fluid neighbours.
    // With a wall method that keeps wall particles out of the sums only the viscous
    // terms (when they act with wall particles) enter the rows.
    if (const auto& request = s.fluid_force(); request.active) {
      loads_ = true;
      load_ = st.accumulates(request.field, kWall);
      s.add_fluid_force_writer();
    }
    const bool diffusion = delta_ > 0;
    st.run([this, diffusion](StepContext<D>& c) {
      if (riemann_)
        dispatch<true>(c, diffusion);
      else
        dispatch<false>(c, diffusion);
    });
  }

 private:
  template <bool Riemann>
  void dispatch(StepContext<D>& c, bool diffusion) {
    if (viscosity_ && diffusion)
      dispatch_terms<Riemann, true, true>(c);
    else if (viscosity_)
      dispatch_terms<Riemann, true, false>(c);
    else if (diffusion)
      dispatch_terms<Riemann, false, true>(c);
    else
      dispatch_terms<Riemann, false, false>(c);
  }
  // A staggered integrator asks for one rate at a time (StepContext::terms): each choice
  // is its own loop, which keeps the loop's live values in registers.
  template <bool Riemann, bool Viscosity, bool Diffusion>
  void dispatch_terms(StepContext<D>& c) {
    const bool frozen = !c.neighbours.frozen.empty();
    switch (c.terms) {
      case RateTerms::acceleration:
        return frozen ? run<Riemann, Viscosity, Diffusion, true, false, true>(c)
                      : run<Riemann, Viscosity, Diffusion, true, false, false>(c);
      case RateTerms::density_rate:
        return frozen ? run<Riemann, Viscosity, Diffusion, false, true, true>(c)
                      : run<Riemann, Viscosity, Diffusion, false, true, false>(c);
      case RateTerms::all:
        break;
    }
    return frozen ? run<Riemann, Viscosity, Diffusion, true, true, true>(c)
                  : run<Riemann, Viscosity, Diffusion, true, true, false>(c);
  }
  // Frozen: x_ij read from the list (dual time stepping's acoustic sub-steps), else from
  // the positions. Every input of the pair loop is a local, so that the compiler keeps it
  // in a register: the writes through a and drho could otherwise alias the members.
  template <bool Riemann, bool Viscosity, bool Diffusion, bool WantForce, bool WantDensity,
            bool Frozen>
  void run(StepContext<D>& c) {
    constexpr bool want_force = WantForce, want_density = WantDensity;
    const Vec<D>* const x = c[x_].data();
    const Vec<D>* const u = c[u_].data();
    const double* const p = c[p_].data();
    const double* const m = c[m_].data();
    const double* const rho = c[rho_].data();
    const std::uint8_t* const kind = c[kind_].data();
    const double* const rest = phases_ ? c[rest_].data() : nullptr;  // rho_k, or none
    Vec<D>* const a = c[a_].data();
    double* const drho = c[drho_].data();
    const NeighbourList* const list = &c.neighbours;  // a pointer: the row copies its captures
    const auto& nl = *list;
    const std::uint32_t* const offset = nl.offset.data();
    const std::uint32_t* const pair_j = nl.j.data();
    const double* const pair_x = nl.frozen.data();
    const std::uint8_t* const image = nl.image.empty() ? nullptr : nl.image.data();
    const auto* const shift = nl.shift.data();
    const std::size_t n = c.size();
    // Per particle once: p/rho^2, V = m/rho and 1/rho (capacity kept between evaluations),
    // so that the pair loop multiplies where it would divide.
    p_over_rho2_.resize(n);
    volume_.resize(n);
    inv_rho_.resize(n);
    double* const p_over_rho2 = p_over_rho2_.data();
    double* const volume = volume_.data();
    double* const inv_rho = inv_rho_.data();
    for_each_particle(n, [&](std::size_t i) {
      inv_rho[i] = 1 / rho[i];
      p_over_rho2[i] = p[i] * inv_rho[i] * inv_rho[i];
      volume[i] = m[i] * inv_rho[i];
    });
    const double h = h_, c0 = c0_, beta = beta_, hydro = hydro_, rho0c0 = rho0c0_, rho0g = rho0g_;
    const double eta2 = 0.01 * h * h;
    const double inv_rho0 = inv_rho0_;
    const double three_over_c0 = 3 / c0, inv_rho0c0 = 1 / rho0c0;
    const double diffusion_coef = 2 * delta_ * h * c0;
    const double alpha_c0 = alpha_ * c0;
    const double nu = nu_;
    const Vec<D>* const uw = laminar_ && viscous_walls_ ? c[uw_].data() : nullptr;
    const bool exclude_walls = exclude_walls_, viscous_walls = viscous_walls_,
               volume_continuity = volume_continuity_, density_product = density_product_;
    double* rate = nullptr;
    if constexpr (Viscosity) rate = c[rate_out_].data();
    Vec<D>* const load = want_force && loads_ ? c[load_].data() : nullptr;  // on wall particles
    // The row of particle i; with WallRows also the rows of the wall particles (the fluid
    // force on them, for rigid bodies), compiled apart so that a scene without bodies
    // runs the loop without them.
    // The laminar term is compiled in only where it acts (nu > 0 and the acceleration
    // asked for): measured, a run-time test of it in the pair loop costs 2-3 % without it.
    // Captured by value: the pair loop then reads its inputs from registers or the stack,
    // not through a reference each pair (GCC 12 reloaded them for every pair; about 2 %).
    auto row = [=, this](std::size_t i, auto wall_rows, auto laminar_term) {
      constexpr bool WallRows = decltype(wall_rows)::value;
      constexpr bool laminar = decltype(laminar_term)::value && want_force;
      if constexpr (Viscosity && want_force) rate[i] = 0;
      const bool wall_row = WallRows && kind[i] != kFluid;
      if (!WallRows && kind[i] != kFluid) return;
      const Vec<D> xi = x[i];
      const Vec<D> ui = u[i];
      const double pi = p[i], rhoi = rho[i], pi_term = p_over_rho2[i];
      // The hydrostatic density difference of i's phase, rho_k g z_ji/c0^2.
      [[maybe_unused]] const double hydro_i = rest ? hydro * rest[i] * inv_rho0 : hydro;
      double force[D] = {};   // sum_j m_j (pressure bracket + Pi_ij) F_ij x_ij
      double divergence = 0;  // sum_j (m_j or V_j) u_ij . x_ij F_ij
      double diffusion = 0;   // sum_j psi_ij (-F_ij r^2)/(r^2 + eta^2) V_j
      double max_rate = 0;
      double laminar_sum[D] = {};  // sum_j nu (V_j + m_j/rho_i) F r^2/(r^2 + eta^2) u_ij
      // The velocity i takes in the laminar term: 2 u_w - u~_w on a wall row.
      [[maybe_unused]] const Vec<D> ui_laminar = uw && wall_row ? uw[i] : ui;
      const double inv_rhoi = inv_rho[i];
      const KernelRow kv(*list, i);
      const std::size_t k1 = offset[i + 1];
      for (std::size_t k = offset[i]; k < k1; ++k) {
        const std::uint32_t j = pair_j[k];
        const bool wall = kind[j] != kFluid;
        Vec<D> xij;
        if constexpr (Frozen) {
          xij = Eigen::Map<const Vec<D>>(pair_x + D * k);
        } else {
          xij = xi - x[j];
          if (image && image[k] != NeighbourList::kSameImage)
            for (int d = 0; d < D; ++d) xij[d] += shift[image[k]][d];
        }
        const double f = kv.f(k);
        const double mj = m[j];
        const double ux = (ui - u[j]).dot(xij);
        double coef = 0;  // of m_j F_ij x_ij in the acceleration
        if (exclude_walls && (wall || wall_row)) {
        } else if constexpr (Riemann) {
          // The linearised acoustic Riemann problem along x_ij with the dissipation limiter
          // of Zhang, Hu & Adams (2017, J. Comput. Phys. 335:605, eqs. 18-20, 25):
          // U_L - U_R = -u_ij.x_ij / r (> 0 in compression), beta = min(3 (U_L - U_R)+/c0, 1),
          //   2 P* = p_i + p_j + rho0 c0 beta (U_L - U_R)+,
          //   2 (u_i - u*) . grad_i W_ij = (u_ij.x_ij + r (p_i - p_j - rho0 g z_ji)/(rho0 c0))
          //   F_ij,
          // the pressure jump less its hydrostatic part, so that water at rest stays so.
          const double r = std::sqrt(xij.squaredNorm());
          if constexpr (want_force) {
            // Branch-free in the sign of u_ij . x_ij (random from pair to pair; measured: a
            // branch on it cost a sixth of the loop, 2.53 against 2.09 s on SPHERIC test 2).
            const double inv_r = r > 0 ? 1 / r : 0.0;
            const double compression = std::max(-ux, 0.0) * inv_r;
            const double limiter = std::min(three_over_c0 * compression, 1.0);
            coef = (pi + p[j] + rho0c0 * limiter * compression) * inv_rhoi * inv_rho[j];
          }
          if constexpr (want_density) {
            const double p_jump = pi - p[j] + rho0g * xij[D - 1];
            divergence += volume[j] * (ux + r * p_jump * inv_rho0c0) * f;
          }
        } else {
          if constexpr (want_density) divergence += (volume_continuity ? volume[j] : mj) * ux * f;
          if constexpr (want_force)
            coef = density_product ? (pi + p[j]) * inv_rhoi * inv_rho[j] : pi_term + p_over_rho2[j];
        }
        if constexpr (Viscosity || Diffusion || laminar) {
          const double r2 = xij.squaredNorm();
          const double inv = 1.0 / (r2 + eta2);
          if constexpr (laminar)
            if (viscous_walls || !(wall || wall_row)) {
              const Vec<D>& uj = wall ? uw[j] : u[j];
              const double scale = nu * (volume[j] + mj * inv_rhoi) * f * r2 * inv;
              for (int d = 0; d < D; ++d) laminar_sum[d] += scale * (ui_laminar[d] - uj[d]);
            }
          if constexpr (Viscosity && want_force) {
            if (viscous_walls || !(wall || wall_row)) {
              // A branch on the sign of u_ij . x_ij: measured faster than a branch-free form,
              // which pays the division by rho_ij for every pair.
              const double s = ux * inv;
              max_rate = std::max(max_rate, std::abs(s));
              if (ux < 0) {
                const double mu = h * s;
                coef += (-alpha_c0 * mu + beta * mu * mu) / (0.5 * (rhoi + rho[j]));
              }
            }
          }
          if constexpr (Diffusion && want_density)
            if (!wall && (!rest || rest[j] == rest[i]))
              diffusion += (rho[j] - rhoi - hydro_i * xij[D - 1]) * (-f * r2) * inv * volume[j];
        }
        if constexpr (want_force) {
          const double scale = mj * coef * f;
          for (int d = 0; d < D; ++d) force[d] += scale * xij[d];
        }
      }
      if constexpr (WallRows)
        if (wall_row) {  // m_k a_k = -m_k sum_f m_f (...) F_kf x_kf
          for (int d = 0; d < D; ++d) load[i][d] += m[i] * (laminar_sum[d] - force[d]);
          return;
        }
      if constexpr (want_force) {
        for (int d = 0; d < D; ++d) a[i][d] += laminar_sum[d] - force[d];
        if constexpr (Viscosity) rate[i] = max_rate;
      }
      if constexpr (want_density) {
        double rate_i = volume_continuity || Riemann ? rhoi * divergence : divergence;
        if constexpr (Diffusion) rate_i += diffusion_coef * diffusion;
        drho[i] += rate_i;
      }
    };
    auto rows = [&](auto wall_rows) {
      if (laminar_ && want_force)
        for_each_particle(n, [&](std::size_t i) { row(i, wall_rows, std::true_type{}); });
      else
        for_each_particle(n, [&](std::size_t i) { row(i, wall_rows, std::false_type{}); });
    };
    if (load)
      rows(std::true_type{});
    else
      rows(std::false_type{});
  }
  bool volume_continuity_, density_product_, hydrostatic_, riemann_;
  double alpha_, beta_, delta_, nu_;
  bool laminar_ = false;  // nu > 0
  VectorField wall_velocity_;
  Reading<VectorField> wall_u_, uw_;
  Reading<KindColumn> wall_kind_;
  Writing<VectorField> uw_out_;
  bool exclude_walls_ = false, viscous_walls_ = true, viscosity_ = false;
  double h_ = 0, c0_ = 0, hydro_ = 0, rho0c0_ = 0, rho0g_ = 0, inv_rho0_ = 0;
  std::vector<double> p_over_rho2_, volume_, inv_rho_;
  bool phases_ = false;  // the scene has several rest densities
  Reading<ScalarField> rest_;
  bool loads_ = false;  // the fluid force on the wall particles is asked for
  Writing<VectorField> load_;
  ScalarField rate_;
  Reading<VectorField> x_, u_;
  Reading<ScalarField> p_, rho_, m_;
  Reading<KindColumn> kind_;
  Writing<VectorField> a_;
  Writing<ScalarField> drho_, rate_out_;
};

}  // namespace

void register_weakly_compressible(Registry& registry) {
  registry.add_component<WeaklyCompressibleFluid>(
      {"fluid.wcsph",
       "fluid",
       "continuity, pressure gradient, artificial and laminar viscosity and density diffusion "
       "in one neighbour pass",
       "seed eqs. (31)-(33); Monaghan (1992); Morris, Fox & Zhu (1997); Molteni & Colagrossi "
       "(2009); Fourtakas et al. (2019); docs/physics/fluid.md 2.12",
       "D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij (volume: rho_i sum_j V_j u_ij . grad_i W_ij)\n"
       "  + 2 delta h c0 sum_j psi_ij (x_ji . grad_i W_ij)/(r_ij^2 + 0.01 h^2) V_j  (fluid j; "
       "of i's rest density when there are several)\n"
       "Du_i/Dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij + g\n"
       "Pi_ij = (-alpha c0 mu_ij + beta mu_ij^2)/rho_ij for u_ij . x_ij < 0, "
       "mu_ij = h u_ij . x_ij/(r_ij^2 + 0.01 h^2)\n"
       "nu > 0: Du_i/Dt += nu sum_j (V_j + m_j/rho_i) (x_ij . grad_i W_ij)/(r_ij^2 + 0.01 h^2) "
       "u_ij (Morris et al. 1997), dt <= 0.125 h^2/nu\n"
       "the same rates as fluid.continuity + fluid.momentum + viscosity.artificial + "
       "viscosity.laminar + diffusion.density with the same options, to round-off\n"
       "riemann: Du_i/Dt = -sum_j m_j 2 P*_ij/(rho_i rho_j) grad_i W_ij, 2 P* = p_i + p_j + "
       "rho0 c0 beta (U_L - U_R)+, beta = min(3 (U_L - U_R)+/c0, 1), U_L - U_R = -u_ij.x_ij/r\n"
       "  D rho_i/Dt = rho_i sum_j V_j (u_ij.x_ij + r (p_i - p_j - rho0 g z_ji)/(rho0 c0)) F_ij  "
       "(Zhang, Hu & Adams 2017)",
       {choice("continuity_form", "mass", {"mass", "volume"},
               "mass: sum m_j u_ij.gradW; volume: rho_i sum (m_j/rho_j) u_ij.gradW"),
        choice("momentum_form", "density_squared", {"density_squared", "density_product"},
               "density_squared: p_i/rho_i^2 + p_j/rho_j^2; density_product: (p_i + p_j)/(rho_i "
               "rho_j)"),
        number("alpha", 0.1, "-",
               "artificial viscosity, linear coefficient (0 with beta = 0: no viscosity)", 0, 1),
        number("beta", 0, "-", "artificial viscosity, quadratic coefficient", 0, 2),
        number("delta", 0.1, "-", "density diffusion coefficient (0: no diffusion)", 0, 1),
        number("nu", 0, "m^2/s",
               "laminar kinematic viscosity, in place of viscosity.laminar (not beside it: "
               "both would write the no-slip wall velocity); water at 20 C: 1.0e-6; 0: none",
               0, 1e3),
        choice("diffusion_form", "fourtakas", {"fourtakas", "molteni_colagrossi"},
               "fourtakas: minus the hydrostatic density difference; molteni_colagrossi: "
               "plain"),
        choice("pressure_form", "central", {"central", "riemann"},
               "central: the pressure and continuity terms above (momentum_form, "
               "continuity_form); riemann: the low-dissipation Riemann form of Zhang, Hu & "
               "Adams (2017), usually with alpha = delta = 0")}});
}

}  // namespace flumen::fluid
