// Dynamic boundary particles (DBC; Crespo, Gomez-Gesteira & Dalrymple 2007).
#include <algorithm>

#include "boundaries.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// Wall particles obey the continuity equation and the EOS but keep their prescribed
// position and velocity: D rho_b/Dt = sum_f m_f u_bf . grad_b W_bf over fluid
// neighbours f; rho_b is clamped to >= rho0 before the EOS (DualSPHysics JSphCpu).
// The fluid feels them through the ordinary momentum and viscosity sums.
template <int D>
class DynamicBoundaryCrespo2007 final : public Component<D> {
 public:
  explicit DynamicBoundaryCrespo2007(const Parameters& p)
      : no_slip_(p.string("viscosity") == "no_slip") {}
  void setup(SetupContext<D>& s) override {
    s.declare_walls({.particles_in_sums = true, .viscous_wall_particles = no_slip_});
    rho0_ = s.constants().density;
    auto clamp = s.add_stage({.name = "wall_density_clamp", .phase = Phase::state});
    const auto kinds = clamp.reads(field::kind);
    const auto density = clamp.updates(field::density, kWall);
    clamp.run([this, kinds, density](StepContext<D>& c) {
      const auto rho = c[density];
      const auto kind = c[kinds];
      for_each_particle(rho.size(), [&](std::size_t i) {
        if (kind[i] == kWall) rho[i] = std::max(rho[i], rho0_);
      });
    });
    auto st = s.add_stage({.name = "wall_continuity", .phase = Phase::rates});
    const auto position = st.reads(field::position);
    const auto velocity = st.reads(field::velocity);
    const auto mass = st.reads(field::mass);
    const auto kind_in = st.reads(field::kind);
    const auto rate = st.accumulates(field::density_rate);
    st.run([=](StepContext<D>& c) {
      const auto x = c[position];
      const auto u = c[velocity];
      const auto m = c[mass];
      const auto kind = c[kind_in];
      const auto drho = c[rate];
      const auto& nl = c.neighbours;
      for_each_particle(c.size(), [&](std::size_t i) {
        if (kind[i] != kWall) return;
        double sum = 0;
        const KernelRow kv(nl, i);
        for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
          const std::uint32_t j = nl.j[k];
          if (kind[j] != kFluid) continue;
          sum += m[j] * (u[i] - u[j]).dot(nl.displacement(x, i, k)) * kv.f(k);
        }
        drho[i] += sum;
      });
    });
  }

 private:
  bool no_slip_;
  double rho0_ = 1000;
};

}  // namespace
}  // namespace flumen

namespace flumen::boundaries {

void register_dynamic(Registry& registry) {
  registry.add_component<DynamicBoundaryCrespo2007>(
      {"boundary.dynamic",
       "boundary",
       "dynamic boundary particles: walls evolve density by continuity and the EOS",
       "Crespo, Gomez-Gesteira & Dalrymple (2007) CMC 5(3):173; docs/physics/boundaries.md 5c",
       "D rho_w/Dt = sum_f m_f u_wf . grad_w W_wf,  rho_w >= rho0,  p_w = EOS(rho_w)\n"
       "wall particles keep their prescribed position and velocity",
       {wall_viscosity("no_slip",
                       "no_slip: viscous terms act between fluid and wall particles at the wall "
                       "velocity; free_slip: not")}});
}

}  // namespace flumen::boundaries
