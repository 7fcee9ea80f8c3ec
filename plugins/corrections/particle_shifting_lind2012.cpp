// Particle shifting (Lind et al. 2012) with free-surface detection.
#include <cmath>

#include "corrections.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// Each rate evaluation (fresh neighbour list) stores, per fluid particle i,
//   grad C_i = sum_j V_j grad_i W_ij           (concentration gradient), and
//   div r_i  = -sum_j V_j x_ij . grad_i W_ij   (= d in the bulk; smaller at a surface),
// over fluid and wall neighbours (V_j = m_j/rho_j). After the step the particle moves by
//   delta r_i = -A h |u_i| dt grad C_i
// (Lind et al. 2012, J. Comput. Phys. 231:1499, Fickian shifting; the coefficient
// D = A h |u| dt of Skillen et al. 2013, CMAME 265:163, A = 2 as in DualSPHysics). A
// particle with div r_i below `surface_threshold` (1.5 in 2D, 2.75 in 3D; Lind et al.)
// is at a free surface and shifts only tangentially, delta r - (delta r . n) n with
// n = -grad C/|grad C| (or not at all, "surface": "none"). The velocity is not corrected
// (the first-order Taylor correction of Lind et al. is neglected, as in DualSPHysics).
template <int D>
class ParticleShiftingLind2012 final : public Component<D> {
 public:
  explicit ParticleShiftingLind2012(const Parameters& p)
      : a_(p.number("coefficient")),
        threshold_(p.number("surface_threshold")),
        tangential_(p.string("surface") == "tangential") {}
  void setup(SetupContext<D>& s) override {
    h_ = s.constants().smoothing_length;
    if (threshold_ <= 0) threshold_ = D == 2 ? 1.5 : 2.75;
    auto& P = s.particles();
    gradient_ = P.add_vector(s.instance_field("concentration_gradient"), s.component_name());
    divergence_ = P.add_scalar(s.instance_field("position_divergence"), s.component_name(), D);
    auto gradient = s.add_stage({.name = "shifting_gradient", .phase = Phase::rates});
    x_ = gradient.reads(field::position);
    rho_ = gradient.reads(field::density);
    m_ = gradient.reads(field::mass);
    kind_ = gradient.reads(field::kind);
    grad_out_ = gradient.writes(gradient_);
    div_out_ = gradient.writes(divergence_);
    gradient.run([this](StepContext<D>& c) { gradients(c); });
    // x_i += dr_i: an update of the fluid positions.
    auto st = s.add_stage({.name = "particle_shifting", .phase = Phase::post_step});
    u_ = st.reads(field::velocity);
    kind_ = st.reads(field::kind);
    grad_in_ = st.reads(gradient_);
    div_in_ = st.reads(divergence_);
    x_out_ = st.updates(field::position, kFluid);
    st.run([this](StepContext<D>& c) { shift(c); });
  }

 private:
  void gradients(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto m = c[m_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto grad = c[grad_out_];
    const auto div = c[div_out_];
    const auto& nl = c.neighbours;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> g = Vec<D>::Zero();
      double d = 0;
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        const Vec<D> xij = nl.displacement(x, i, k);
        const double v = m[j] / rho[j];
        g += (v * kv.f(k)) * xij;
        d -= v * kv.f(k) * xij.squaredNorm();
      }
      grad[i] = g;
      div[i] = d;
    });
  }
  void shift(StepContext<D>& c) {
    const auto x = c[x_out_];
    const auto u = c[u_];
    const auto kind = c[kind_];
    const auto grad = c[grad_in_];
    const auto div = c[div_in_];
    const double scale = a_ * h_ * c.dt;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> dr = -(scale * u[i].norm()) * grad[i];
      if (div[i] < threshold_) {
        const double g = grad[i].norm();
        if (!tangential_ || g == 0) return;
        const Vec<D> n = -grad[i] / g;
        dr -= dr.dot(n) * n;
      }
      x[i] += dr;
    });
  }
  double a_, threshold_;
  bool tangential_;
  double h_ = 0;
  VectorField gradient_;
  ScalarField divergence_;
  Reading<VectorField> x_, u_, grad_in_;
  Reading<ScalarField> rho_, m_, div_in_;
  Reading<KindColumn> kind_;
  Writing<VectorField> grad_out_, x_out_;
  Writing<ScalarField> div_out_;
};

}  // namespace

namespace corrections {

void register_shifting(Registry& registry) {
  registry.add_component<ParticleShiftingLind2012>(
      {"correction.shifting",
       "correction",
       "particle shifting against clustering, tangential at a free surface",
       "Lind, Xu, Stansby & Rogers (2012) J. Comput. Phys. 231:1499; Skillen et al. (2013) "
       "CMAME 265:163 (D = A h |u| dt)",
       "delta r_i = -A h |u_i| dt grad C_i,  grad C_i = sum_j V_j grad_i W_ij\n"
       "free surface where div r_i = -sum_j V_j x_ij . grad_i W_ij < threshold:\n"
       "  delta r_i -> delta r_i - (delta r_i . n_i) n_i,  n_i = -grad C_i / |grad C_i|",
       {number("coefficient", 2, "-", "A in the shifting coefficient D = A h |u| dt (1-6)", 0, 10),
        number("surface_threshold", 0, "-",
               "free surface where div r < this; 0: 1.5 in 2D, 2.75 in 3D (Lind et al. 2012)", 0,
               3),
        choice("surface", "tangential", {"tangential", "none"},
               "at a free surface: shift along it only, or not at all")}});
}

}  // namespace corrections
}  // namespace flumen
