// Fixed dummy wall particles with extrapolated pressure (Adami, Hu & Adams 2012).
#include <algorithm>

#include "boundaries.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// Each rate evaluation, wall particle w takes the Shepard-weighted pressure of its
// fluid neighbours f plus the hydrostatic (and wall-acceleration) correction
// (Adami et al. 2012, eq. 27; docs/physics/boundaries.md 5c):
//   p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf,  x_wf = x_w - x_f,
// and rho_w = EOS^-1(p_w); with no fluid neighbour p_w = 0, rho_w = rho0. The fluid
// feels the walls through the ordinary momentum and viscosity sums; in continuity the
// wall moves with its prescribed velocity. Negative extrapolated pressures are kept
// unless `clamp_negative` (which prevents the wall from pulling fluid).
template <int D>
class DummyBoundaryAdami2012 final : public Component<D> {
 public:
  explicit DummyBoundaryAdami2012(const Parameters& p)
      : clamp_(p.boolean("clamp_negative")), no_slip_(p.string("viscosity") == "no_slip") {}
  void setup(SetupContext<D>& s) override {
    s.claim_wall_state();
    s.declare_walls({.particles_in_sums = true, .viscous_wall_particles = no_slip_});
    g_ = s.constants().template gravity_vector<D>();
    rho0_ = s.constants().density;
    auto st = s.add_stage({.name = "wall_pressure_extrapolation", .phase = Phase::state});
    x_ = st.reads(field::position);
    st.reads(field::pressure, kFluid);  // read through p_: the fluid part of the same field
    st.reads(field::density, kFluid);
    a_ = st.reads(field::acceleration, kWall);
    kind_ = st.reads(field::kind);
    p_ = st.writes(field::pressure, kWall);
    rho_ = st.writes(field::density, kWall);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  void run(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto a = c[a_];
    const auto kind = c[kind_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto& nl = c.neighbours;
    for_each_particle(c.size(), [&](std::size_t w) {
      if (kind[w] != kWall) return;
      double sum_w = 0, sum_p = 0;
      Vec<D> sum_rx = Vec<D>::Zero();
      const KernelRow kv(nl, w);
      for (std::size_t k = nl.begin(w); k < nl.end(w); ++k) {
        const std::uint32_t f = nl.j[k];
        if (kind[f] != kFluid) continue;
        const double W = kv.w(k);
        sum_w += W;
        sum_p += p[f] * W;
        sum_rx += (rho[f] * W) * nl.displacement(x, w, k);
      }
      if (sum_w <= 0) {
        p[w] = 0;
        rho[w] = rho0_;
        return;
      }
      double pw = (sum_p + (g_ - a[w]).dot(sum_rx)) / sum_w;
      if (clamp_) pw = std::max(pw, 0.0);
      p[w] = pw;
      rho[w] = c.eos.density_of(pw);
    });
  }
  bool clamp_, no_slip_;
  Vec<D> g_;
  double rho0_ = 1000;
  Reading<VectorField> x_, a_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> p_, rho_;
};

}  // namespace

namespace boundaries {

void register_dummy(Registry& registry) {
  registry.add_component<DummyBoundaryAdami2012>(
      {"boundary.dummy",
       "boundary",
       "fixed dummy wall particles, pressure extrapolated from the fluid with the hydrostatic term",
       "Adami, Hu & Adams (2012) J. Comput. Phys. 231:7057, eqs. 27-28; "
       "docs/physics/boundaries.md 5c",
       "p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf,  rho_w = "
       "EOS^-1(p_w)\n"
       "(p_w = 0, rho_w = rho0 without fluid neighbours)",
       {boolean("clamp_negative", false, "set negative extrapolated wall pressures to zero"),
        wall_viscosity("no_slip",
                       "no_slip: viscous terms act between fluid and wall particles at the wall "
                       "velocity; free_slip: not")}});
}

}  // namespace boundaries
}  // namespace flumen
