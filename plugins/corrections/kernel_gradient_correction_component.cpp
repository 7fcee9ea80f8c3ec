// The kernel-gradient correction as a component: L_i for the stages that ask for it.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "corrections.hpp"
#include "flumen/gradient_correction.hpp"
#include "flumen/parallel.hpp"
#include "kernel_gradient_correction.hpp"

namespace flumen {
namespace {

// Each rate evaluation, before the rates (phase state), every fluid particle i gets
//   L_i = A_i^-1,  A_i = sum_j V_j grad_i W_ij (x) (x_j - x_i)
// (seed slides 40-41; Randles & Libersky 1996; Bonet & Lok 1999; docs/physics/fluid.md 2.10), over
// all neighbours or fluid ones only (`walls`), V_j = m_j/rho_j. Wall particles get the
// identity, the uncorrected gradient, and so does a fluid particle where A_i is not to
// be trusted (docs/physics/fluid.md 2.10 guard): |det A_i| < min_determinant (A = I on a full
// lattice) or fewer neighbours within the support than min_neighbour_fraction of a full
// lattice support, (pi R^2 or 4/3 pi R^3)/dp^d, e.g. isolated particles, a thin jet. Stages that
// name "gradient_correction": true (fluid.continuity, fluid.momentum, or a plugin's own, through
// flumen/gradient_correction.hpp) then use L_i grad_i W_ij. The fallbacks are counted and written
// into summary.json.
template <int D>
class KernelGradientCorrection final : public Component<D> {
 public:
  explicit KernelGradientCorrection(const Parameters& p)
      : min_determinant_(p.number("min_determinant")),
        neighbour_fraction_(p.number("min_neighbour_fraction")),
        fluid_only_(false) {}

  void setup(SetupContext<D>& s) override {
    fluid_only_ = !s.walls().particles_in_sums;  // as the fluid sums (the boundary decides)
    auto& P = s.particles();
    const double support = s.constants().support_radius / s.constants().spacing;
    const double full = D == 2 ? std::numbers::pi * support * support
                               : 4.0 / 3.0 * std::numbers::pi * std::pow(support, 3);
    min_neighbours_ = static_cast<std::size_t>(std::ceil(neighbour_fraction_ * full));
    for (int r = 0; r < D; ++r)
      rows_[r] = P.add_vector(kGradientCorrectionRows[r], s.component_name());
    auto st = s.add_stage({.name = "kernel_gradient_correction", .phase = Phase::state});
    x_ = st.reads(field::position);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    for (int r = 0; r < D; ++r) rows_out_[r] = st.writes(rows_[r]);
    st.run([this](StepContext<D>& c) { compute(c); });
    s.add_summary_figure("fallbacks", [this] { return double(fallbacks_); });
    s.add_summary_figure("fallbacks_max_per_evaluation", [this] { return double(most_); });
    s.add_summary_figure("evaluations", [this] { return double(evaluations_); });
  }

  // The counters of the summary figures, so that a resumed run reports the whole run.
  void save_state(ComponentState& state) const override {
    state.put("fallbacks", fallbacks_);
    state.put("most", most_);
    state.put("evaluations", evaluations_);
  }
  void restore_state(const ComponentState& state) override {
    fallbacks_ = state.integer("fallbacks");
    most_ = state.integer("most");
    evaluations_ = state.integer("evaluations");
  }

 private:
  void compute(StepContext<D>& c) {
    const auto x = c[x_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    // Scratch grows once; no allocation while the particle count stays.
    volume_.resize(c.size());
    if (fluid_only_) mask_.resize(c.size());
    for_each_particle(c.size(), [&](std::size_t i) {
      volume_[i] = m[i] / rho[i];
      if (fluid_only_) mask_[i] = kind[i] == kFluid;
    });
    std::array<std::span<Vec<D>>, D> rows;
    for (int r = 0; r < D; ++r) rows[r] = c[rows_out_[r]];
    const std::span<const std::uint8_t> include =
        fluid_only_ ? std::span<const std::uint8_t>(mask_) : std::span<const std::uint8_t>();
    std::atomic<long> fallbacks{0};
    for_each_particle(c.size(), [&](std::size_t i) {
      using Matrix = Eigen::Matrix<double, D, D>;
      Matrix L = Matrix::Identity();
      if (kind[i] == kFluid &&
          !corrections::renormalisation_matrix<D>(i, x, volume_, c.neighbours, include,
                                                  min_determinant_, min_neighbours_, L))
        ++fallbacks;
      for (int r = 0; r < D; ++r) rows[r][i] = L.row(r).transpose();
    });
    fallbacks_ += fallbacks.load();
    most_ = std::max(most_, fallbacks.load());
    ++evaluations_;
  }

  double min_determinant_, neighbour_fraction_;
  std::size_t min_neighbours_ = 0;
  bool fluid_only_;
  std::array<VectorField, D> rows_;
  std::array<Writing<VectorField>, D> rows_out_;
  Reading<VectorField> x_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  std::vector<double> volume_;
  std::vector<std::uint8_t> mask_;
  long fallbacks_ = 0, most_ = 0, evaluations_ = 0;
};

}  // namespace

namespace corrections {

void register_kernel_gradient(Registry& registry) {
  registry.add_component<KernelGradientCorrection>(
      {"correction.kernel_gradient",
       "correction",
       "first-order kernel-gradient correction L_i for the stages that ask for it",
       "seed slides 40-41; Randles & Libersky (1996) CMAME 139:375; Bonet & Lok (1999) CMAME "
       "180:97; docs/physics/fluid.md 2.10",
       "A_i = sum_j V_j grad_i W_ij (x) (x_j - x_i),  L_i = A_i^-1,  V_j = m_j/rho_j\n"
       "(L_i = I where |det A_i| < min_determinant or too few neighbours: a fallback,\n"
       "counted in summary.json)\n"
       "corrected gradient: L_i sum_j V_j (f_j - f_i) grad_i W_ij, exact for linear f",
       {number("min_determinant", 0.1, "-",
               "below this |det A_i| (1 in the bulk, ~1/4 at a free edge, ~1/20 at a free "
               "corner) the particle keeps the uncorrected gradient",
               0, 1),
        number("min_neighbour_fraction", 0.5, "-",
               "with fewer neighbours than this fraction of a full lattice support the "
               "particle keeps the uncorrected gradient (0: no such test)",
               0, 1)},
       {{"walls", "",
         "the boundary component now decides whether wall particles enter the sums "
         "(docs/scene-format.md, \"Choosing a wall method\"); remove the key"}}});
}

}  // namespace corrections
}  // namespace flumen
