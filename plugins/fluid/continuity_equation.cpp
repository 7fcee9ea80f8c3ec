// Continuity equation for fluid particles (seed eq. 31).
#include "fluid_components.hpp"
#include "flumen/error.hpp"
#include "flumen/gradient_correction.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

#include <optional>

namespace flumen::fluid {
namespace {

// D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij ("mass" form; docs/physics/fluid.md), or
// rho_i sum_j (m_j/rho_j) u_ij . grad_i W_ij ("volume" form, as DualSPHysics JSphCpu).
// The sum runs over all neighbours (fluid and wall, walls at their wall velocity).
// Reads position, velocity, mass, density; accumulates density_rate of fluid particles.
template <int D>
class ContinuityEquation final : public Component<D> {
 public:
  explicit ContinuityEquation(const Parameters& p)
      : density_ratio_(p.string("form") == "volume"),
        exclude_walls_(false),
        corrected_(p.boolean("gradient_correction")) {}
  void setup(SetupContext<D>& s) override {
    if (s.particles().provided("rest_density") && !density_ratio_)
      throw InputError(
          "the scene has fluids of several rest densities (a sediment phase); set \"form\": "
          "\"volume\", which takes a neighbour by its volume m_j/rho_j "
          "(docs/physics/sediment.md 8.1)");
    // Wall particles are neighbours in the sum for particle walls only (the boundary
    // component's decision).
    exclude_walls_ = !s.walls().particles_in_sums;
    auto st = s.add_stage({.name = "continuity", .phase = Phase::rates});
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    m_ = st.reads(field::mass);
    rho_ = st.reads(field::density);
    kind_ = st.reads(field::kind);
    drho_ = st.accumulates(field::density_rate);
    if (corrected_) correction_rows_ = read_gradient_correction(st);
    st.run([this](StepContext<D>& c) {
      if (corrected_)
        run<true>(c);
      else
        run<false>(c);
    });
  }

 private:
  // With the correction, grad_i W_ij -> L_i grad_i W_ij, so that u_ij . L_i grad_i W_ij =
  // (L_i^T u_ij) . x_ij F_ij (Bonet & Lok 1999; docs/physics/fluid.md 2.10): the velocity
  // divergence of a linear field is then exact, at a free surface too.
  template <bool Corrected>
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto drho = c[drho_];
    const auto& nl = c.neighbours;
    std::optional<GradientCorrectionView<D>> correction;
    if constexpr (Corrected) correction.emplace(c, correction_rows_);
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Eigen::Matrix<double, D, D> Lt;
      if constexpr (Corrected) Lt = correction->matrix(i).transpose();
      double sum = 0;
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (exclude_walls_ && kind[j] != kFluid) continue;
        Vec<D> uij = u[i] - u[j];
        if constexpr (Corrected) uij = Lt * uij;
        const double uxw = uij.dot(nl.displacement(x, i, k)) * kv.f(k);
        sum += density_ratio_ ? m[j] * uxw / rho[j] : m[j] * uxw;
      }
      drho[i] += density_ratio_ ? rho[i] * sum : sum;
    });
  }
  Reading<VectorField> x_, u_;
  Reading<ScalarField> m_, rho_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> drho_;
  GradientCorrectionRows<D> correction_rows_;
  bool density_ratio_, exclude_walls_, corrected_;
};

}  // namespace

void register_continuity(Registry& registry) {
  registry.add_component<ContinuityEquation>(
      {"fluid.continuity",
       "fluid",
       "density rate of fluid particles from the velocity divergence",
       "seed eq. (31); Monaghan (1992); DualSPHysics form: Crespo et al. (2015) CPC 187:204",
       "mass:   D rho_i/Dt = sum_j m_j u_ij . grad_i W_ij\n"
       "volume: D rho_i/Dt = rho_i sum_j V_j u_ij . grad_i W_ij,  V_j = m_j/rho_j\n"
       "gradient_correction: grad_i W_ij -> L_i grad_i W_ij (correction.kernel_gradient)",
       {choice("form", "mass", {"mass", "volume"},
               "mass: sum m_j u_ij.gradW; volume: rho_i sum (m_j/rho_j) u_ij.gradW"),
        boolean("gradient_correction", false,
                "use the corrected kernel gradient L_i grad W (needs the component "
                "correction.kernel_gradient)")},
       {{"form", "seed", "renamed \"mass\" (sum_j m_j u_ij . grad W)"},
        {"form", "dualsphysics", "renamed \"volume\" (rho_i sum_j V_j u_ij . grad W)"},
        {"walls", "",
         "the boundary component now decides whether wall particles enter the sum "
         "(docs/scene-format.md, \"Choosing a wall method\"); remove the key"}}});
}

}  // namespace flumen::fluid
