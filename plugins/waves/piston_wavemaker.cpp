// A piston wavemaker: moves a wall object along +x with the stroke Biesel's transfer
// function gives for the asked wave height, optionally with Madsen's second-order term.
#include <cmath>
#include <numbers>

#include "linear_wave_theory.hpp"
#include "paddle_site.hpp"
#include "waves.hpp"

namespace flumen {
namespace {

// X(t) = (S0/2) r(s) sin(w s) [+ A2 r(s) sin(2 w s)],  s = t - t0,  S0 = H / (H/S0)_Biesel,
// A2 from Madsen (1971) for order 2 (docs/physics/waves.md 6.5, 6.7); the velocity and the
// acceleration are the analytic derivatives (never differenced).
template <int D>
class PistonWavemaker final : public Component<D> {
 public:
  explicit PistonWavemaker(const Parameters& p)
      : object_(p.string("object")),
        height_(p.number("wave_height")),
        period_(p.number("period")),
        ramp_periods_(p.number("ramp_periods")),
        depth_(p.number("depth")),
        t0_(p.number("start_time")),
        order_(static_cast<int>(p.integer("order"))) {}

  void setup(SetupContext<D>& s) override {
    group_ = s.object_index(object_);
    const waves::PaddleSite site = waves::find_paddle_site(s, group_, object_);
    const waves::PaddleWave wave =
        waves::paddle_wave(s, site, depth_, period_, "paddle '" + object_ + "'");
    depth_used_ = wave.depth, omega_ = wave.omega, k_ = wave.k;
    stroke_ = height_ / waves::piston_height_to_stroke(k_ * depth_used_);
    second_ = order_ == 2 ? waves::madsen_second_order_amplitude(height_, k_, depth_used_) : 0;
    s.add_summary_figure("depth", [this] { return depth_used_; });
    s.add_summary_figure("wave_number", [this] { return k_; });
    s.add_summary_figure("stroke", [this] { return stroke_; });
    s.add_summary_figure("second_order_amplitude", [this] { return second_; });
    auto st = s.add_stage({.name = "wavemaker:" + object_, .phase = Phase::boundary_motion});
    state_ = st.writes_object(group_);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  void run(StepContext<D>& c) const {
    const double s = c.time - t0_, ramp = ramp_periods_ * period_;
    const auto f1 = waves::ramped_harmonic(s, omega_, ramp);
    const auto f2 = waves::ramped_harmonic(s, 2 * omega_, ramp);
    ObjectState<D>& o = c[state_];
    o.origin0 = Vec<D>::Zero();
    o.origin = o.velocity = o.acceleration = Vec<D>::Zero();
    o.origin[0] = 0.5 * stroke_ * f1.value + second_ * f2.value;
    o.velocity[0] = 0.5 * stroke_ * f1.rate + second_ * f2.rate;
    o.acceleration[0] = 0.5 * stroke_ * f1.second_rate + second_ * f2.second_rate;
    o.rotation.setIdentity();
    o.angular_velocity.setZero();
    o.angular_acceleration.setZero();
  }

  std::string object_;
  double height_, period_, ramp_periods_, depth_, t0_;
  int order_;
  double depth_used_ = 0, omega_ = 0, k_ = 0, stroke_ = 0, second_ = 0;
  std::uint32_t group_ = 0;
  Writing<ObjectEntry> state_;
};

}  // namespace

namespace waves {

void register_piston(Registry& registry) {
  registry.add_component<PistonWavemaker>(
      {"wavemaker.piston",
       "wavemaker",
       "piston wavemaker: moves a wall object along +x to make regular waves of a given "
       "height and period (Biesel's linear stroke, optionally Madsen's second-order term)",
       "Biesel & Suquet (1951); Madsen (1971); seed slide 48; docs/physics/waves.md 6.5",
       "X(t) = (S0/2) r(t) sin(w t) + A2 r(t) sin(2 w t),  w = 2 pi/T,  w^2 = g k tanh(kd)\n"
       "S0 = H (sinh 2kd + 2kd) / (4 sinh^2 kd);  A2 = 0 (order 1) or\n"
       "A2 = (H^2 / 32 d) (3 cosh kd / sinh^3 kd - 2/m1), m1 = H/S0 (order 2)\n"
       "r = (1 - cos(pi t/T_r))/2 for t < T_r = ramp_periods T, then 1",
       {required(text("object", "",
                      "wall object (geometry /name) to move: a vertical paddle at the "
                      "upstream end, its wet face toward +x")),
        required(
            number("wave_height", 0, "m", "wave height H (crest to trough) to make", 1e-9, 1e3)),
        required(number("period", 0, "s", "wave period T", 1e-6, 1e6)),
        number("ramp_periods", 2, "-",
               "length of the cosine ramp of the stroke, in wave periods (0: none)", 0, 1e3),
        integer("order", 1,
                "1: Biesel's linear stroke; 2: with Madsen's (1971) second-order term, which "
                "suppresses the free second harmonic",
                1, 2),
        number("depth", 0, "m",
               "still-water depth d at the paddle (default 0: read from the fluid within 3 dp "
               "of the paddle's face)",
               0, 1e4),
        number("start_time", 0, "s", "the paddle starts at t0; at rest before", 0, 1e9)}});
}

}  // namespace waves
}  // namespace flumen
