// Artificial stress against the tensile instability (Monaghan 2000; Gray et al. 2001).
#include <cmath>

#include "corrections.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// Adds the term R_ij f_ij^n to the momentum bracket (docs/physics/fluid.md 2.8; seed section 3.3):
//   Du_i/Dt += -sum_j m_j R_ij f_ij^n grad_i W_ij,  f_ij = W(r_ij)/W(dp),  R_ij = R_i + R_j,
//   R_i = eps_neg |p_i|/rho_i^2 for p_i < 0,  eps_pos p_i/rho_i^2 for p_i > 0,
// with n = 4, eps_neg = 0.2, eps_pos = 0.01 (the values DualSPHysics uses; Monaghan 2000,
// J. Comput. Phys. 159:290, sets eps_pos = 0). The repulsion grows as particles clump
// (f -> W(0)/W(dp) > 1) where the pressure is negative. Pairwise antisymmetric.
template <int D>
class ArtificialStressMonaghan2000 final : public Component<D> {
 public:
  explicit ArtificialStressMonaghan2000(const Parameters& p)
      : eps_neg_(p.number("epsilon_negative")),
        eps_pos_(p.number("epsilon_positive")),
        n_(p.number("exponent")) {}
  void setup(SetupContext<D>& s) override {
    // Its wall-pair terms do not yet write their reaction on rigid bodies' walls.
    if (s.fluid_force().active)
      throw InputError(
          "the scene has rigid bodies, whose fluid force this component does not "
          "yet give; use fluid.wcsph, which sums the same terms and gives it");
    const auto& c = s.constants();
    inv_w_dp_ = 1.0 / s.kernel().value(c.spacing, c.smoothing_length);
    stress_ = s.particles().add_scalar(s.instance_field("artificial_stress"), s.component_name());
    auto coefficient =
        s.add_stage({.name = "artificial_stress_coefficient", .phase = Phase::state});
    p_ = coefficient.reads(field::pressure, kFluid);
    rho_ = coefficient.reads(field::density, kFluid);
    kind_ = coefficient.reads(field::kind);
    stress_out_ = coefficient.writes(stress_);
    coefficient.run([this](StepContext<D>& c) { coefficients(c); });
    auto st = s.add_stage({.name = "artificial_stress", .phase = Phase::rates});
    x_ = st.reads(field::position);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    stress_in_ = st.reads(stress_);
    a_ = st.accumulates(field::acceleration, kFluid);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  void coefficients(StepContext<D>& c) const {
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto R = c[stress_out_];
    for_each_particle(c.size(), [&](std::size_t i) {
      const double q = p[i] / (rho[i] * rho[i]);
      R[i] = kind[i] != kFluid ? 0.0 : (q < 0 ? -eps_neg_ * q : eps_pos_ * q);
    });
  }
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto R = c[stress_in_];
    const auto a = c[a_];
    const auto& nl = c.neighbours;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (kind[j] != kFluid) continue;
        const double f = std::pow(kv.w(k) * inv_w_dp_, n_);
        sum += (m[j] * (R[i] + R[j]) * f * kv.f(k)) * nl.displacement(x, i, k);
      }
      a[i] -= sum;
    });
  }
  double eps_neg_, eps_pos_, n_;
  double inv_w_dp_ = 0;
  ScalarField stress_;
  Reading<VectorField> x_;
  Reading<ScalarField> p_, rho_, m_, stress_in_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> stress_out_;
  Writing<VectorField> a_;
};

}  // namespace

namespace corrections {

void register_artificial_stress(Registry& registry) {
  registry.add_component<ArtificialStressMonaghan2000>(
      {"correction.artificial_stress",
       "correction",
       "Monaghan artificial stress against the tensile instability (negative pressures)",
       "Monaghan (2000) J. Comput. Phys. 159:290; Gray, Monaghan & Swift (2001) CMAME 190:6641; "
       "docs/physics/fluid.md 2.8",
       "Du_i/Dt += -sum_j m_j (R_i + R_j) f_ij^n grad_i W_ij,  f_ij = W(r_ij)/W(dp)\n"
       "R_i = eps_neg |p_i|/rho_i^2 (p_i < 0),  eps_pos p_i/rho_i^2 (p_i > 0)",
       {number("epsilon_negative", 0.2, "-", "eps for p < 0", 0, 10),
        number("epsilon_positive", 0.01, "-", "eps for p > 0 (0: Monaghan's original)", 0, 10),
        number("exponent", 4, "-", "n in f^n, f = W(r)/W(dp)", 1, 10)}});
}

}  // namespace corrections
}  // namespace flumen
