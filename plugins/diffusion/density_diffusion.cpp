// Density diffusion (delta-SPH) in the continuity equation between fluid particles.
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"

namespace flumen {
namespace {

// D_i += 2 delta h c0 sum_j psi_ij (x_ji . grad_i W_ij)/(r_ij^2 + eta^2) V_j, eta^2 = 0.01 h^2,
// over fluid neighbours j, with x_ji . grad_i W_ij = -F_ij r_ij^2 >= 0 and
//   molteni_colagrossi: psi_ij = rho_j - rho_i               (Molteni & Colagrossi 2009);
//   fourtakas:          psi_ij = rho_j - rho_i - rho^H_ji     (Fourtakas et al. 2019),
// where rho^H_ji = rho0 g (z_i - z_j) / c0^2 is the hydrostatic density difference,
// linearised: the exact rho0[(1 + rho0 g z_ij/B)^(1/gamma) - 1] differs by a relative
// O(rho0 g z_ij/B) < 1e-2 x it over a kernel support (docs/physics/fluid.md 2.6). The flux is
// antisymmetric, so total mass is conserved. Accumulates density_rate of fluid particles.
template <int D>
class DensityDiffusion final : public Component<D> {
 public:
  explicit DensityDiffusion(const Parameters& p)
      : delta_(p.number("delta")), hydrostatic_(p.string("form") == "fourtakas") {}
  void setup(SetupContext<D>& s) override {
    if (s.particles().provided("rest_density"))
      throw InputError(
          "the scene has fluids of several rest densities (a sediment phase), across which "
          "this diffusion would smear the jump of density; use fluid.wcsph's \"delta\", "
          "which diffuses within a phase (docs/physics/sediment.md 8.1)");
    const auto& c = s.constants();
    h_ = c.smoothing_length;
    c0_ = s.eos().reference_sound_speed();
    rho0_ = c.density;
    g_up_ = -c.gravity[D - 1];
    auto st = s.add_stage({.name = "density_diffusion", .phase = Phase::rates});
    x_ = st.reads(field::position);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    drho_ = st.accumulates(field::density_rate, kFluid);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto drho = c[drho_];
    const auto& nl = c.neighbours;
    const double coef = 2 * delta_ * h_ * c0_, eta2 = 0.01 * h_ * h_;
    const double hydro = hydrostatic_ ? rho0_ * g_up_ / (c0_ * c0_) : 0.0;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      double sum = 0;
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (kind[j] != kFluid) continue;
        const Vec<D> xij = nl.displacement(x, i, k);
        const double r2 = xij.squaredNorm();
        const double psi = rho[j] - rho[i] - hydro * xij[D - 1];
        sum += psi * (-kv.f(k) * r2) / (r2 + eta2) * m[j] / rho[j];
      }
      drho[i] += coef * sum;
    });
  }
  double delta_;
  bool hydrostatic_;
  double h_ = 0, c0_ = 0, rho0_ = 0, g_up_ = 0;
  Reading<VectorField> x_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> drho_;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_diffusion, registry) {
  using namespace flumen;
  registry.add_component<DensityDiffusion>(
      {"diffusion.density",
       "diffusion",
       "delta-SPH density diffusion between fluid particles",
       "Molteni & Colagrossi (2009) CPC 180:861; Fourtakas et al. (2019) Comput. Fluids "
       "190:346; docs/physics/fluid.md 2.6",
       "D rho_i/Dt += 2 delta h c0 sum_j psi_ij (x_ji . grad_i W_ij)/(r_ij^2 + 0.01 h^2) V_j\n"
       "molteni_colagrossi: psi_ij = rho_j - rho_i\n"
       "fourtakas:          psi_ij = rho_j - rho_i - rho0 g (z_i - z_j)/c0^2",
       {number("delta", 0.1, "-", "diffusion coefficient delta", 0, 1),
        choice("form", "fourtakas", {"fourtakas", "molteni_colagrossi"},
               "fourtakas: minus the hydrostatic density difference; molteni_colagrossi: plain")}});
}
