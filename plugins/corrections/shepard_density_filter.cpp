// Shepard density filter (Colagrossi & Landrini 2003; seed eq. 37).
#include <vector>

#include "corrections.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// Every `interval` steps, at the first rate evaluation of the step (fresh neighbours),
//   rho_i <- sum_j m_j W_ij / sum_j (m_j/rho_j) W_ij,  j over the fluid particles
// within the support including i itself (seed eq. 37, the Shepard kernel
// W_ij / sum_k V_k W_ik applied to the density; Colagrossi & Landrini 2003,
// J. Comput. Phys. 191:448). It removes the high-frequency density noise; use it instead of
// diffusion.density, not with it. It does not conserve sum m_i/rho_i exactly.
template <int D>
class ShepardDensityFilter final : public Component<D> {
 public:
  explicit ShepardDensityFilter(const Parameters& p) : interval_(p.integer("interval")) {}
  void setup(SetupContext<D>& s) override {
    w0_ = s.kernel().value(0, s.constants().smoothing_length);
    auto st = s.add_stage({.name = "shepard_density_filter", .phase = Phase::state});
    rho_ = st.updates(field::density, kFluid);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    st.run([this](StepContext<D>& c) { filter(c); });
  }

  void save_state(ComponentState& state) const override { state.put("last_step", last_step_); }
  void restore_state(const ComponentState& state) override {
    last_step_ = state.integer("last_step");
  }

 private:
  void filter(StepContext<D>& c) {
    if (c.step == 0 || c.step % interval_ != 0 || c.step == last_step_) return;
    last_step_ = c.step;
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto& nl = c.neighbours;
    filtered_.resize(c.size());  // grows once; no allocation per step after that
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      double sm = m[i] * w0_, sv = m[i] / rho[i] * w0_;
      const KernelRow kv(nl, i);
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nl.j[k];
        if (kind[j] != kFluid) continue;
        sm += m[j] * kv.w(k);
        sv += m[j] / rho[j] * kv.w(k);
      }
      filtered_[i] = sm / sv;
    });
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] == kFluid) rho[i] = filtered_[i];
    });
  }
  long interval_;
  double w0_ = 0;
  long last_step_ = -1;
  std::vector<double> filtered_;
  Writing<ScalarField> rho_;
  Reading<ScalarField> m_;
  Reading<KindColumn> kind_;
};

}  // namespace

namespace corrections {

void register_shepard(Registry& registry) {
  registry.add_component<ShepardDensityFilter>(
      {"correction.shepard_filter",
       "correction",
       "Shepard density filter every N steps (instead of density diffusion)",
       "seed eq. (37); Colagrossi & Landrini (2003) J. Comput. Phys. 191:448; "
       "docs/physics/fluid.md 2.9",
       "every N steps: rho_i <- sum_j m_j W_ij / sum_j V_j W_ij (j over fluid, including i)",
       {integer("interval", 30, "apply the filter every this many steps", 1, 1000000)}});
}

}  // namespace corrections
}  // namespace flumen
