// A velocity damping zone: absorbs the waves at the end of a flume (passive absorption).
#include <algorithm>
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "waves.hpp"

namespace flumen {
namespace {

// After each step, over the fluid particles,
//   u <- u max(0, 1 - dt beta xi^2),  xi = clip((x - x_start)/(x_end - x_start), 0, 1),
// a quadratic profile rising from 0 at x_start to 1 at x_end (DualSPHysics JDsDamping,
// redumax = 10 1/s; docs/physics/waves.md 6.8). x_end < x_start makes a zone that rises
// toward -x (at the upstream end of a flume).
template <int D>
class DampingZone final : public Component<D> {
 public:
  explicit DampingZone(const Parameters& p)
      : x_start_(p.number("x_start")), x_end_(p.number("x_end")), beta_(p.number("strength")) {}

  void setup(SetupContext<D>& s) override {
    if (x_start_ == x_end_)
      throw InputError("/x_end: the zone has no length (x_end = x_start = " +
                       waves::format_number(x_start_) + " m)");
    const auto& k = s.constants();
    const double lo = std::min(x_start_, x_end_), hi = std::max(x_start_, x_end_);
    if (hi < k.domain_min[0] || lo > k.domain_max[0])
      throw InputError("/x_start: the zone [" + waves::format_number(lo) + ", " +
                       waves::format_number(hi) + "] m lies outside the domain along x");
    auto st =
        s.add_stage({.name = "damping:" + s.instance_field("zone"), .phase = Phase::post_step});
    x_ = st.reads(field::position);
    kind_ = st.reads(field::kind);
    u_ = st.updates(field::velocity, kFluid);
    st.run([this](StepContext<D>& c) { damp(c); });
  }

 private:
  void damp(StepContext<D>& c) const {
    const auto x = c[x_];
    const auto kind = c[kind_];
    const auto u = c[u_];
    const double scale = c.dt * beta_, inv = 1 / (x_end_ - x_start_);
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      const double xi = (x[i][0] - x_start_) * inv;
      if (xi <= 0) return;
      const double e = std::min(xi, 1.0);
      u[i] *= std::max(0.0, 1 - scale * e * e);
    });
  }

  double x_start_, x_end_, beta_;
  Reading<VectorField> x_;
  Reading<KindColumn> kind_;
  Writing<VectorField> u_;
};

}  // namespace

namespace waves {

void register_damping_zone(Registry& registry) {
  registry.add_component<DampingZone>(
      {"damping.zone",
       "damping",
       "velocity damping over a band of x with a quadratic profile: absorbs waves at the end "
       "of a flume (several zones: give each a \"name\")",
       "DualSPHysics JDsDamping (Altomare et al. 2017); docs/physics/waves.md 6.8",
       "u <- u max(0, 1 - dt beta xi^2),  xi = clip((x - x_start)/(x_end - x_start), 0, 1)",
       {required(number("x_start", 0, "m", "where the damping starts (xi = 0)")),
        required(number("x_end", 0, "m",
                        "where it reaches full strength (xi = 1) and stays there beyond; "
                        "x_end < x_start damps toward -x")),
        number("strength", 10, "1/s", "the largest damping rate beta", 0, 1e6)}});
}

}  // namespace waves
}  // namespace flumen
