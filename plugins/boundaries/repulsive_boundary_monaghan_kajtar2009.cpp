// Repulsive boundary force of Monaghan & Kajtar (2009) from wall particles.
#include <algorithm>
#include <cmath>

#include "boundaries.hpp"
#include "flumen/error.hpp"
#include "flumen/parallel.hpp"

namespace flumen {
namespace {

// a_a += sum_k (K/beta) x_ak / (r_ak (r_ak - d)) Phi(r_ak) 2 m_k/(m_a + m_k) over wall
// particles k (Monaghan & Kajtar 2009, eq. 3.1; with d = 0 the original 1/r^2 form,
// d > 0 the variant of Valizadeh & Monaghan 2015; r - d clipped at 0.01 dp), with
// Phi(r) = 1.8 (1 - q/2)^4 (1 + 2q), q = r/h (GPUSPH MKForce; PHYSICS.md 5a.iii),
// beta = dp / (wall particle spacing) = 1 for the lattice walls, and K = g H_max by
// default (GPUSPH MK_K). The walls take no part in the SPH sums: name fluid.continuity
// and fluid.momentum with "walls": "exclude". Wall state is set to p = 0, rho = rho0.
template <int D>
class RepulsiveBoundaryMonaghanKajtar2009 final : public Component<D> {
 public:
  explicit RepulsiveBoundaryMonaghanKajtar2009(const Parameters& p)
      : k_(p.number("strength")), d_(p.number("offset")) {}
  void setup(SetupContext<D>& s) override {
    s.claim_wall_state();
    const auto& c = s.constants();
    h_ = c.smoothing_length;
    dp_ = c.spacing;
    rho0_ = c.density;
    const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] +
                               c.gravity[2] * c.gravity[2]);
    if (k_ <= 0) k_ = g * c.fluid_height;
    if (!(k_ > 0))
      throw InputError("/strength: no gravity or fluid height to choose K = g H; set strength");
    s.add_stage({"wall_rest_state",
                 Phase::state,
                 {"kind", "density@wall", "pressure@wall"},
                 {"density@wall", "pressure@wall"},
                 {},
                 [this](StepContext<D>& c) {
                   auto rho = c.particles.density();
                   auto p = c.particles.pressure();
                   const auto kind = c.particles.kind();
                   for_each_particle(rho.size(), [&](std::size_t i) {
                     if (kind[i] == kWall) rho[i] = rho0_, p[i] = 0;
                   });
                 }});
    s.add_stage({"repulsive_wall_force",
                 Phase::rates,
                 {"position", "mass", "kind"},
                 {},
                 {"acceleration@fluid"},
                 [this](StepContext<D>& c) { run(c); }});
  }

 private:
  void run(StepContext<D>& c) const {
    auto& P = c.particles;
    const auto x = P.position();
    const auto m = P.mass();
    const auto kind = P.kind();
    auto a = P.acceleration();
    const auto& nl = c.neighbours;
    const double support = 2 * h_;
    for_each_particle(P.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
        const std::uint32_t k = nl.j[q];
        if (kind[k] != kWall) continue;
        const Vec<D> xik = x[i] - x[k];
        const double r = xik.norm();
        if (r >= support || r <= 0) continue;
        const double s = r / h_, t = 1 - 0.5 * s;
        const double phi = 1.8 * t * t * t * t * (1 + 2 * s);
        const double gap = std::max(r - d_, 0.01 * dp_);
        sum += (k_ * phi * 2 * m[k] / (m[i] + m[k]) / (r * gap)) * xik;
      }
      a[i] += sum;
    });
  }
  double k_, d_, h_ = 0, dp_ = 0, rho0_ = 1000;
};

}  // namespace

namespace boundaries {

void register_repulsive(Registry& registry) {
  registry.add_component<RepulsiveBoundaryMonaghanKajtar2009>(
      {"boundary.repulsive",
       "boundary",
       "repulsive force from wall particles (Monaghan & Kajtar 2009); walls excluded from SPH sums",
       "Monaghan & Kajtar (2009) CPC 180:1811, eq. 3.1; PHYSICS.md 5a.iii",
       {number("strength", 0, "m^2/s^2", "K of the force; 0: g H_max", 0, 1e9),
        number("offset", 0, "m", "d in x/(r (r - d)); 0: the original 1/r^2 form", 0, 1)}});
}

}  // namespace boundaries
}  // namespace flumen
