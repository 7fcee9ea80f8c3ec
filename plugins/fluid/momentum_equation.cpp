// Pressure term of the momentum equation for fluid particles (seed eq. 32).
#include "fluid_components.hpp"
#include "flumen/error.hpp"
#include "flumen/gradient_correction.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

#include <optional>

namespace flumen::fluid {
namespace {

// Du_i/Dt += -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij ("density_squared"), or
// -sum_j m_j (p_i + p_j)/(rho_i rho_j) grad_i W_ij ("density_product", as DualSPHysics);
// docs/physics/fluid.md.
// Both are antisymmetric in i, j, so pairwise momentum is conserved. Gravity is added
// by the core. Reads position, pressure, density, mass; accumulates acceleration.
template <int D>
class MomentumEquation final : public Component<D> {
 public:
  explicit MomentumEquation(const Parameters& p)
      : symmetric_(p.string("form") == "density_product"),
        exclude_walls_(false),
        corrected_(p.boolean("gradient_correction")) {}
  void setup(SetupContext<D>& s) override {
    if (s.particles().provided("rest_density") && !symmetric_)
      throw InputError(
          "the scene has fluids of several rest densities (a sediment phase); set \"form\": "
          "\"density_product\", which takes a neighbour by its volume m_j/rho_j "
          "(docs/physics/sediment.md 8.1)");
    // Its wall-pair terms do not yet write their reaction on rigid bodies' walls.
    if (s.fluid_force().active)
      throw InputError(
          "the scene has rigid bodies, whose fluid force this component does not "
          "yet give; use fluid.wcsph, which sums the same terms and gives it");
    // Wall particles are neighbours in the sum for particle walls only (the boundary
    // component's decision).
    exclude_walls_ = !s.walls().particles_in_sums;
    auto st = s.add_stage({.name = "pressure_gradient", .phase = Phase::rates});
    x_ = st.reads(field::position);
    p_ = st.reads(field::pressure);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    a_ = st.accumulates(field::acceleration);
    if (corrected_) correction_rows_ = read_gradient_correction(st);
    st.run([this](StepContext<D>& c) {
      if (corrected_)
        run<true>(c);
      else
        run<false>(c);
    });
  }

 private:
  // With the correction, grad_i W_ij -> (L_i + L_j)/2 grad_i W_ij, still antisymmetric
  // in i, j, so that linear momentum stays conserved (the symmetrised corrected gradient
  // of Bonet & Lok 1999, sect. 3; docs/physics/fluid.md 2.10 offers it as an option).
  template <bool Corrected>
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto p = c[p_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto a = c[a_];
    const auto& nl = c.neighbours;
    std::optional<GradientCorrectionView<D>> correction;
    if constexpr (Corrected) correction.emplace(c, correction_rows_);
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Eigen::Matrix<double, D, D> Li;
      if constexpr (Corrected) Li = correction->matrix(i);
      Vec<D> sum = Vec<D>::Zero();
      const double pi_term = p[i] / (rho[i] * rho[i]);
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (exclude_walls_ && kind[j] != kFluid) continue;
        const double bracket =
            symmetric_ ? (p[i] + p[j]) / (rho[i] * rho[j]) : pi_term + p[j] / (rho[j] * rho[j]);
        if constexpr (Corrected)
          sum += (0.5 * m[j] * bracket * kv.f(k)) *
                 ((Li + correction->matrix(j)) * nl.displacement(x, i, k));
        else
          sum += (m[j] * bracket * kv.f(k)) * nl.displacement(x, i, k);
      }
      a[i] -= sum;
    });
  }
  Reading<VectorField> x_;
  Reading<ScalarField> p_, rho_, m_;
  Reading<KindColumn> kind_;
  Writing<VectorField> a_;
  GradientCorrectionRows<D> correction_rows_;
  bool symmetric_, exclude_walls_, corrected_;
};

}  // namespace

void register_momentum(Registry& registry) {
  registry.add_component<MomentumEquation>(
      {"fluid.momentum",
       "fluid",
       "pressure-gradient acceleration of fluid particles",
       "seed eq. (32) (erratum: the bracket is a scalar); Monaghan (1992)",
       "density_squared: Du_i/Dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij + g\n"
       "density_product: Du_i/Dt = -sum_j m_j (p_i + p_j)/(rho_i rho_j) grad_i W_ij + g\n"
       "gradient_correction: grad_i W_ij -> (L_i + L_j)/2 grad_i W_ij (antisymmetric in i, j)",
       {choice("form", "density_squared", {"density_squared", "density_product"},
               "density_squared: p_i/rho_i^2 + p_j/rho_j^2; density_product: (p_i + p_j)/(rho_i "
               "rho_j)"),
        boolean("gradient_correction", false,
                "use the symmetrised corrected gradient (L_i + L_j)/2 grad W (needs the "
                "component correction.kernel_gradient)")},
       {{"form", "seed", "renamed \"density_squared\" (p_i/rho_i^2 + p_j/rho_j^2)"},
        {"form", "symmetric", "renamed \"density_product\" ((p_i + p_j)/(rho_i rho_j))"},
        {"walls", "",
         "the boundary component now decides whether wall particles enter the sum "
         "(docs/scene-format.md, \"Choosing a wall method\"); remove the key"}}});
}

}  // namespace flumen::fluid
