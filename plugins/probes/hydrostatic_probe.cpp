// How far a tank is from rest: pressure against the hydrostatic profile, largest speed.
#include <cmath>

#include "probes.hpp"

namespace flumen {
namespace {

// At the end of the run, over the fluid particles (docs/physics/diagnostics.md 9.3, 5c still-water
// test):
//   pressure_l2 = sqrt( sum (p_i - p_h(z_i))^2 / sum p_h(z_i)^2 ),
//   p_h(z) = rho0 |g| (surface - z) + p(rho0),  z the coordinate along -g,
//   max_speed = max |u_i| / sqrt(|g| (surface - bottom)),
// written as summary figures (for studies of wall methods and resolution).
template <int D>
class HydrostaticProbe final : public Component<D> {
 public:
  explicit HydrostaticProbe(const Parameters& p)
      : surface_(p.number("surface")), bottom_(p.number("bottom")) {}
  void setup(SetupContext<D>& s) override {
    particles_ = &s.particles();
    g_ = s.constants().template gravity_vector<D>();
    rho0_ = s.constants().density;
    p0_ = s.eos().pressure_of(rho0_);
    // Both figures come from one pass over the final state (the first call measures).
    s.add_summary_figure("pressure_l2", [this] { return (result_ = measure()).first; });
    s.add_summary_figure("max_speed", [this] { return result_.second; });
  }

 private:
  std::pair<double, double> measure() const {
    const auto& P = *particles_;
    const auto x = P.position();
    const auto u = P.velocity();
    const auto p = P.pressure();
    const auto kind = P.kind();
    const double g = g_.norm();
    const Vec<D> up = -g_ / g;
    double err = 0, ref = 0, umax = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (kind[i] != kFluid) continue;
      const double ph = rho0_ * g * (surface_ - up.dot(x[i]));
      err += (p[i] - p0_ - ph) * (p[i] - p0_ - ph);
      ref += ph * ph;
      umax = std::max(umax, u[i].norm());
    }
    return {std::sqrt(err / ref), umax / std::sqrt(g * (surface_ - bottom_))};
  }
  double surface_, bottom_;
  const ParticleStore<D>* particles_ = nullptr;
  Vec<D> g_;
  double rho0_ = 0, p0_ = 0;
  std::pair<double, double> result_{NAN, NAN};
};

}  // namespace

namespace probes {

void register_hydrostatic(Registry& registry) {
  registry.add_component<HydrostaticProbe>(
      {"probe.hydrostatic",
       "probe",
       "still water: pressure error against the hydrostatic profile and the largest speed, at "
       "the end of the run (summary figures)",
       "docs/physics/diagnostics.md 9.3 (relative L2), 5c (still-water test)",
       "pressure_l2 = sqrt(sum (p_i - p_h(z_i))^2 / sum p_h(z_i)^2),  p_h = rho0 |g| (surface - "
       "z)\n"
       "max_speed = max |u_i| / sqrt(|g| (surface - bottom))",
       {required(number("surface", 0, "m", "height of the free surface at rest (along -g)")),
        number("bottom", 0, "m", "height of the bottom (the depth scales the speed)")}});
}

}  // namespace probes
}  // namespace flumen
