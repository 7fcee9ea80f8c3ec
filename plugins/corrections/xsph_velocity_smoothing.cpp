// XSPH velocity smoothing for the particle motion (Monaghan 1989; seed eq. 36).
#include "corrections.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// XSPH (Monaghan 1989; seed eq. 36): after each step the particle moves by
//   dt eps sum_j m_j (u_j - u_i) / rho_ij W_ij,  rho_ij = (rho_i + rho_j)/2,
// over fluid neighbours, i.e. it is carried at the smoothed velocity; momentum and
// continuity keep u_i (docs/physics/fluid.md 2.7: eps = 0.5 as GPUSPH; 0.25-0.5). Pairwise
// antisymmetric, so the centre of mass is not moved.
template <int D>
class XsphVelocitySmoothing final : public Component<D> {
 public:
  explicit XsphVelocitySmoothing(const Parameters& p) : eps_(p.number("epsilon")) {}
  void setup(SetupContext<D>& s) override {
    // x_i += eps dt sum_j ...: an update of the fluid positions (it reads x_i).
    auto st = s.add_stage({.name = "xsph", .phase = Phase::post_step});
    u_ = st.reads(field::velocity);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    x_ = st.updates(field::position, kFluid);
    st.run([this](StepContext<D>& c) { move(c); });
  }

 private:
  void move(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto& nl = c.neighbours;
    const double scale = eps_ * c.dt;
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (kind[j] != kFluid) continue;
        sum += (m[j] * kv.w(k) * 2 / (rho[i] + rho[j])) * (u[j] - u[i]);
      }
      x[i] += scale * sum;
    });
  }
  double eps_;
  Reading<VectorField> u_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
  Writing<VectorField> x_;
};

}  // namespace

namespace corrections {

void register_xsph(Registry& registry) {
  registry.add_component<XsphVelocitySmoothing>(
      {"correction.xsph",
       "correction",
       "XSPH: particles move with the velocity smoothed over their neighbours",
       "seed eq. (36); Monaghan (1989) J. Comput. Phys. 82:1; docs/physics/fluid.md 2.7",
       "dx_i/dt = u_i + eps sum_j m_j (u_j - u_i) / rho_ij W_ij,  rho_ij = (rho_i + rho_j)/2",
       {number("epsilon", 0.5, "-", "smoothing factor eps (0.25-0.5)", 0, 1)}});
}

}  // namespace corrections
}  // namespace flumen
