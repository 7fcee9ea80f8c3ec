// The seed's interpolation test as a probe: errors of SPH estimates of a known field.
#include <array>
#include <cmath>

#include "corrections.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "kernel_gradient_correction.hpp"

namespace flumen {
namespace {

// On the fluid particles at the first sample, f = 1 + 4 |x - x_min|^2 (seed slides 39-41;
// docs/physics/diagnostics.md 9.1), V_j = m_j/rho_j, estimated as
//   plain:     <f>_i = sum_j f_j W_ij V_j (i included),  <grad f>_i = sum_j f_j grad_i W_ij V_j
//              (seed eqs. 15-16);
//   shepard:   <f>_i / sum_j W_ij V_j,  <grad f>_i = sum_j (f_j - f_i) grad_i W_ij V_j;
//   corrected: the Shepard value and L_i sum_j (f_j - f_i) grad_i W_ij V_j (slides 40-41).
// Root-mean-square absolute errors over the interior (farther than `band` h from the
// faces of the box [min, max] that holds the fluid) and over that band, as summary
// figures value_l2_interior, value_l2_edge, gradient_l2_interior, gradient_l2_edge.
template <int D>
class InterpolationProbe final : public Component<D> {
 public:
  explicit InterpolationProbe(const Parameters& p)
      : estimator_(p.string("estimator")),
        min_(p.vector("min")),
        max_(p.vector("max")),
        band_(p.number("band")),
        min_determinant_(p.number("min_determinant")) {}
  void setup(SetupContext<D>& s) override {
    h_ = s.constants().smoothing_length;
    w0_ = s.kernel().value(0, h_);
    auto st = s.add_stage({.name = "interpolation_test", .phase = Phase::observe});
    x_ = st.reads(field::position);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    st.run([this](StepContext<D>& c) {
      if (!done_) measure(c);
      done_ = true;
    });
    const char* names[4] = {"value_l2_interior", "value_l2_edge", "gradient_l2_interior",
                            "gradient_l2_edge"};
    for (int k = 0; k < 4; ++k) s.add_summary_figure(names[k], [this, k] { return figures_[k]; });
  }

  void save_state(ComponentState& state) const override { state.put("done", done_); }
  void restore_state(const ComponentState& state) override { done_ = state.number("done") != 0; }

 private:
  void measure(const StepContext<D>& c) {
    const auto x = c[x_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto& nl = c.neighbours;
    const std::size_t n = c.size();
    std::vector<double> V(n), f(n);
    Vec<D> lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = min_[k], hi[k] = max_[k];
    for (std::size_t i = 0; i < n; ++i) {
      V[i] = m[i] / rho[i];
      f[i] = 1 + 4 * (x[i] - lo).squaredNorm();
    }
    std::vector<std::uint8_t> fluid(n);
    for (std::size_t i = 0; i < n; ++i) fluid[i] = kind[i] == kFluid;
    double sum[4] = {0, 0, 0, 0};
    std::size_t count[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != kFluid) continue;
      const double distance = std::min((x[i] - lo).minCoeff(), (hi - x[i]).minCoeff());
      const int edge = distance < band_ * h_;
      double value = f[i] * w0_ * V[i], weight = w0_ * V[i];
      Vec<D> plain = Vec<D>::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (kind[j] != kFluid) continue;
        value += f[j] * kv.w(k) * V[j];
        weight += kv.w(k) * V[j];
        plain += (f[j] * V[j] * kv.f(k)) * nl.displacement(x, i, k);
      }
      Vec<D> gradient = plain;
      if (estimator_ != "plain") {
        Eigen::Matrix<double, D, D> L = Eigen::Matrix<double, D, D>::Identity();
        if (estimator_ == "corrected")
          corrections::renormalisation_matrix<D>(i, x, V, nl, fluid, min_determinant_, 0, L);
        gradient = corrections::corrected_gradient<D>(i, x, V, f, nl, fluid, L);
        value /= weight;
      }
      const Vec<D> exact = 8 * (x[i] - lo);
      sum[edge] += (value - f[i]) * (value - f[i]);
      sum[2 + edge] += (gradient - exact).squaredNorm();
      ++count[edge];
    }
    for (int k = 0; k < 4; ++k) figures_[k] = count[k % 2] ? std::sqrt(sum[k] / count[k % 2]) : NAN;
  }

  std::string estimator_;
  std::vector<double> min_, max_;
  double band_, min_determinant_, h_ = 0, w0_ = 0;
  bool done_ = false;
  Reading<VectorField> x_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  std::array<double, 4> figures_ = {NAN, NAN, NAN, NAN};
};

}  // namespace

namespace corrections {

void register_interpolation_probe(Registry& registry) {
  registry.add_component<InterpolationProbe>(
      {"probe.interpolation",
       "probe",
       "the seed's interpolation test: errors of SPH estimates of f = 1 + 4|x|^2 and its "
       "gradient on the fluid particles, interior and near the edge (summary figures)",
       "seed slides 39-41; docs/physics/diagnostics.md 9.1; Randles & Libersky (1996); Bonet & Lok "
       "(1999)",
       "plain:     <f>_i = sum_j f_j W_ij V_j,  <grad f>_i = sum_j f_j grad_i W_ij V_j\n"
       "shepard:   <f>_i / sum_j W_ij V_j,  sum_j (f_j - f_i) grad_i W_ij V_j\n"
       "corrected: Shepard value,  L_i sum_j (f_j - f_i) grad_i W_ij V_j\n"
       "RMS absolute errors against f = 1 + 4 |x - x_min|^2, grad f = 8 (x - x_min)",
       {choice("estimator", "plain", {"plain", "shepard", "corrected"},
               "which SPH estimates of f and grad f are measured"),
        required(vector("min", {}, "m", "lower corner of the box that holds the fluid")),
        required(vector("max", {}, "m", "upper corner of that box")),
        number("band", 2, "h", "particles closer than this to a face are 'edge'", 0, 100),
        number("min_determinant", 1e-3, "-",
               "corrected: below this |det A_i| the uncorrected gradient is kept", 0, 1)}});
}

}  // namespace corrections
}  // namespace flumen
