// A flap wavemaker: turns a wall object about a horizontal hinge so that its stroke at the
// still-water level is the one Biesel's flap transfer function gives for the asked height.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "linear_wave_theory.hpp"
#include "paddle_site.hpp"
#include "waves.hpp"

namespace flumen {
namespace {

// The still-water level of the flap moves by X(t) = (S0/2) r(s) sin(w s), s = t - t0: the
// flap turns by theta = atan(X / (d - l)) about the hinge at height l above the bed, its
// top toward +x; S0 = H / (H/S0)_flap (docs/physics/waves.md 6.6). The angular velocity and
// acceleration are the analytic derivatives of theta.
template <int D>
class FlapWavemaker final : public Component<D> {
 public:
  explicit FlapWavemaker(const Parameters& p)
      : object_(p.string("object")),
        height_(p.number("wave_height")),
        period_(p.number("period")),
        ramp_periods_(p.number("ramp_periods")),
        hinge_(p.number("hinge")),
        depth_(p.number("depth")),
        t0_(p.number("start_time")) {}

  void setup(SetupContext<D>& s) override {
    group_ = s.object_index(object_);
    const waves::PaddleSite site = waves::find_paddle_site(s, group_, object_);
    const waves::PaddleWave wave =
        waves::paddle_wave(s, site, depth_, period_, "flap '" + object_ + "'");
    depth_used_ = wave.depth, omega_ = wave.omega, k_ = wave.k;
    if (!(hinge_ < depth_used_))
      throw InputError("/hinge: the hinge (" + waves::format_number(hinge_) +
                       " m above the bed) must lie below the still-water level (depth " +
                       waves::format_number(depth_used_) + " m)");
    // Biesel's flap with a raised hinge keeps the wall below the hinge still: a flap object
    // that reaches below its hinge would turn that part the other way (less wave).
    const double hinge_z = site.bed + hinge_;
    if (site.lowest < hinge_z - 0.5 * s.constants().spacing - 1e-9)
      throw InputError("/hinge: the flap '" + object_ +
                       "' reaches down to z = " + waves::format_number(site.lowest) +
                       " m, below its hinge at z = " + waves::format_number(hinge_z) +
                       " m: that part would turn the other way, which the flap's transfer "
                       "function leaves out; make the flap an object above the hinge and the "
                       "wall below it a fixed object");
    stroke_ = height_ / waves::flap_height_to_stroke(k_ * depth_used_, hinge_ / depth_used_);
    arm_ = depth_used_ - hinge_;
    hinge_point_ = Vec<D>::Zero();
    hinge_point_[0] = site.face;
    hinge_point_[D - 1] = hinge_z;
    s.add_summary_figure("depth", [this] { return depth_used_; });
    s.add_summary_figure("wave_number", [this] { return k_; });
    s.add_summary_figure("stroke", [this] { return stroke_; });
    auto st = s.add_stage({.name = "wavemaker:" + object_, .phase = Phase::boundary_motion});
    state_ = st.writes_object(group_);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  void run(StepContext<D>& c) const {
    const auto f = waves::ramped_harmonic(c.time - t0_, omega_, ramp_periods_ * period_);
    // u = X/(d - l), theta = atan u: theta' = u'/(1 + u^2),
    // theta'' = u''/(1 + u^2) - 2 u u'^2/(1 + u^2)^2.
    const double u = 0.5 * stroke_ * f.value / arm_, du = 0.5 * stroke_ * f.rate / arm_,
                 ddu = 0.5 * stroke_ * f.second_rate / arm_;
    const double q = 1 + u * u;
    const double theta = std::atan(u), rate = du / q, second = ddu / q - 2 * u * du * du / (q * q);
    ObjectState<D>& o = c[state_];
    o.origin0 = o.origin = hinge_point_;
    o.velocity = o.acceleration = Vec<D>::Zero();
    // The top turns toward +x: about -z in 2D (x right, y up), about +y in 3D (z up).
    if constexpr (D == 2) {
      o.rotation = Eigen::Rotation2Dd(-theta).toRotationMatrix();
      o.angular_velocity[0] = -rate;
      o.angular_acceleration[0] = -second;
    } else {
      o.rotation = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
      o.angular_velocity = Eigen::Vector3d(0, rate, 0);
      o.angular_acceleration = Eigen::Vector3d(0, second, 0);
    }
  }

  std::string object_;
  double height_, period_, ramp_periods_, hinge_, depth_, t0_;
  double depth_used_ = 0, omega_ = 0, k_ = 0, stroke_ = 0, arm_ = 0;
  Vec<D> hinge_point_ = Vec<D>::Zero();
  std::uint32_t group_ = 0;
  Writing<ObjectEntry> state_;
};

}  // namespace

namespace waves {

void register_flap(Registry& registry) {
  registry.add_component<FlapWavemaker>(
      {"wavemaker.flap",
       "wavemaker",
       "flap wavemaker: turns a wall object about a hinge near the bed to make regular waves "
       "of a given height and period (Biesel's flap transfer function)",
       "Biesel & Suquet (1951); docs/physics/waves.md 6.6",
       "X(t) = (S0/2) r(t) sin(w t) at the still-water level,  theta = atan(X/(d - l)) about "
       "the hinge\n"
       "H/S0 = 4 sinh kd/(sinh 2kd + 2kd) [sinh kd - (cosh kd - cosh kl)/(k (d - l))]\n"
       "r = (1 - cos(pi t/T_r))/2 for t < T_r = ramp_periods T, then 1",
       {required(text("object", "",
                      "wall object (geometry /name) to turn: a vertical flap at the upstream "
                      "end, its wet face toward +x")),
        required(
            number("wave_height", 0, "m", "wave height H (crest to trough) to make", 1e-9, 1e3)),
        required(number("period", 0, "s", "wave period T", 1e-6, 1e6)),
        number("ramp_periods", 2, "-",
               "length of the cosine ramp of the stroke, in wave periods (0: none)", 0, 1e3),
        number("hinge", 0, "m",
               "height l of the hinge above the bed, on the flap's wet face (0: hinged at the "
               "bed); the flap object must lie above it (the wall below a raised hinge is a "
               "fixed object)",
               0, 1e4),
        number("depth", 0, "m",
               "still-water depth d at the flap (default 0: read from the fluid within 3 dp "
               "of the flap's face)",
               0, 1e4),
        number("start_time", 0, "s", "the flap starts at t0; at rest before", 0, 1e9)}});
}

}  // namespace waves
}  // namespace flumen
