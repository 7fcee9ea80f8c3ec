// Prescribed rigid motion of a wall object: translation and rotation as functions of time,
// written into the object's state (the core places its wall particles by it).
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "flumen/error.hpp"
#include "flumen/registry.hpp"
#include "time_series.hpp"

namespace flumen {
namespace {

// f = r(s) sin(w s + phi) and its first two derivatives, w = 2 pi / T, with the cosine
// ramp r = (1 - cos(pi s / T_r))/2 for s < T_r, 1 after (docs/physics/motion.md, 6.1).
struct RampedSine {
  double f = 0, df = 0, ddf = 0;
};
RampedSine ramped_sine(double s, double period, double phase, double ramp) {
  const double pi = std::numbers::pi, w = 2 * pi / period;
  double r = 1, dr = 0, ddr = 0;
  if (ramp > 0 && s < ramp) {
    r = 0.5 * (1 - std::cos(pi * s / ramp));
    dr = 0.5 * pi / ramp * std::sin(pi * s / ramp);
    ddr = 0.5 * (pi / ramp) * (pi / ramp) * std::cos(pi * s / ramp);
  }
  const double sn = std::sin(w * s + phase), cs = std::cos(w * s + phase);
  return {r * sn, dr * sn + r * w * cs, ddr * sn + 2 * dr * w * cs - r * w * w * sn};
}

// The pose of the object about its centre c0, for s = t - t0 (docs/physics/motion.md, 6):
//   origin = c0 + X(s), R(s), with X, X', X'' and the angle theta(s) about the axis:
//   translation linear:      X = v s;
//               sinusoidal:  X = A r(s) sin(w s + phi);
//               time_series: X = the file's x, y (, z), a natural cubic spline;
//   rotation    constant:    theta = |omega| s about omega (an impulsive start at t0);
//               sinusoidal:  theta = Theta r(s) sin(w s + phi) about `axis`;
//               time_series: theta = the file's angle about `axis`.
// At rest before t0. Velocities and accelerations are analytic (or the spline's).
template <int D>
class PrescribedMotion final : public Component<D> {
 public:
  explicit PrescribedMotion(const Parameters& p)
      : object_(p.string("object")),
        translation_(p.string("translation")),
        rotation_(p.string("rotation")),
        file_(p.string("file")),
        velocity_(p.vector("velocity")),
        amplitude_(p.vector("amplitude")),
        omega3_(p.vector("angular_velocity")),
        axis3_(p.vector("axis")),
        centre_(p.vector("centre")),
        angle_amplitude_(p.number("angle_amplitude")),
        period_(p.number("period")),
        phase_(p.number("phase")),
        ramp_(p.number("ramp_time")),
        t0_(p.number("start_time")) {}

  void setup(SetupContext<D>& s) override {
    group_ = s.object_index(object_);
    auto vec = [&](const std::vector<double>& v, const char* key) {
      if (v.empty()) return Vec<D>::Zero().eval();
      if (static_cast<int>(v.size()) != D)
        throw InputError(std::string("/") + key + ": expected " + std::to_string(D) + " numbers");
      Vec<D> out;
      for (int k = 0; k < D; ++k) out[k] = v[k];
      return out;
    };
    v_ = vec(velocity_, "velocity");
    a_ = vec(amplitude_, "amplitude");
    c0_ = vec(centre_, "centre");
    // A number in 2D (about z), 3 numbers in 3D (the schema checks the form).
    if (omega3_.empty()) omega3_ = {0, 0, 0};
    if (omega3_.size() == 1) omega3_ = {0, 0, omega3_[0]};
    axis_ = Eigen::Vector3d::UnitZ();
    if (!axis3_.empty()) {
      if (D == 2) throw InputError("/axis: a 2D object turns about z; leave \"axis\" out");
      axis_ = Eigen::Vector3d(axis3_[0], axis3_[1], axis3_[2]);
      if (!(axis_.norm() > 0)) throw InputError("/axis: the axis must not be zero");
      axis_.normalize();
    }
    const bool sine = translation_ == "sinusoidal" || rotation_ == "sinusoidal";
    if (sine && !(period_ > 0)) throw InputError("/period: a sinusoidal motion needs a period > 0");
    if (rotation_ != "constant" && (omega3_[0] != 0 || omega3_[1] != 0 || omega3_[2] != 0))
      throw InputError(
          "/angular_velocity: only a \"constant\" rotation takes an angular "
          "velocity; this one is \"" +
          rotation_ + "\"");
    const bool series = translation_ == "time_series" || rotation_ == "time_series";
    if (series != !file_.empty())
      throw InputError(series ? "/file: a time_series motion needs the file of its samples"
                              : "/file: a file is read only by a \"time_series\" translation "
                                "or rotation");
    if (series) {
      std::vector<std::string> needed;
      if (translation_ == "time_series")
        for (int k = 0; k < D; ++k) needed.push_back(std::string(1, "xyz"[k]));
      if (rotation_ == "time_series") needed.push_back("angle");
      try {
        series_ = motions::TimeSeries::read(s.scene_path(file_), needed);
      } catch (const InputError& e) {
        throw InputError(std::string("/file: ") + e.what());
      }
    }
    auto st = s.add_stage({.name = "motion:" + object_, .phase = Phase::boundary_motion});
    state_ = st.writes_object(group_);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  // Displacement, velocity and acceleration of the centre at s = t - t0 > 0.
  void translation(double s, Vec<D>& X, Vec<D>& V, Vec<D>& A) const {
    X = V = A = Vec<D>::Zero();
    if (s <= 0) return;
    if (translation_ == "linear") {
      X = v_ * s;
      V = v_;
    } else if (translation_ == "sinusoidal") {
      const RampedSine f = ramped_sine(s, period_, phase_, ramp_);
      X = a_ * f.f;
      V = a_ * f.df;
      A = a_ * f.ddf;
    } else if (translation_ == "time_series") {
      for (int k = 0; k < D; ++k) {
        const auto y = series_.at(k, s);
        X[k] = y.value, V[k] = y.rate, A[k] = y.second_rate;
      }
    }
  }

  void run(StepContext<D>& c) const {
    Vec<D> X, V, A;
    const double s = c.time - t0_;
    translation(s, X, V, A);
    // Angle, angular velocity and acceleration about the unit axis n.
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (rotation_ == "constant" && s >= 0) {
      omega = Eigen::Vector3d(omega3_[0], omega3_[1], omega3_[2]);
      const double angle = omega.norm() * s;
      if (angle > 0) R = Eigen::AngleAxisd(angle, omega.normalized()).toRotationMatrix();
    } else if (s > 0 && rotation_ != "constant") {
      double theta = 0, rate = 0, second = 0;
      if (rotation_ == "sinusoidal") {
        const RampedSine f = ramped_sine(s, period_, phase_, ramp_);
        theta = angle_amplitude_ * f.f, rate = angle_amplitude_ * f.df;
        second = angle_amplitude_ * f.ddf;
      } else {
        const auto y = series_.at(series_.columns() - 1, s);
        theta = y.value, rate = y.rate, second = y.second_rate;
      }
      R = Eigen::AngleAxisd(theta, axis_).toRotationMatrix();
      omega = rate * axis_, alpha = second * axis_;
    }
    ObjectState<D>& o = c[state_];
    o.origin0 = c0_;
    o.origin = c0_ + X;
    o.rotation = R.template topLeftCorner<D, D>();
    o.velocity = V;
    o.acceleration = A;
    if constexpr (D == 2) {
      o.angular_velocity[0] = omega.z();
      o.angular_acceleration[0] = alpha.z();
    } else {
      o.angular_velocity = omega;
      o.angular_acceleration = alpha;
    }
  }

  std::string object_, translation_, rotation_, file_;
  std::vector<double> velocity_, amplitude_, omega3_, axis3_, centre_;
  double angle_amplitude_, period_, phase_, ramp_, t0_;
  Vec<D> v_, a_, c0_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  motions::TimeSeries series_;
  std::uint32_t group_ = 0;
  Writing<ObjectEntry> state_;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_motions, registry) {
  using namespace flumen;
  registry.add_component<PrescribedMotion>(
      {"motion.prescribed",
       "motion",
       "prescribed rigid motion of a wall object (linear, sinusoidal or sampled translation; "
       "constant, sinusoidal or sampled rotation about a centre)",
       "docs/physics/motion.md 6 (piston X(t) = (S0/2) r(t) sin(wt) with a cosine ramp)",
       "origin = c0 + X(t), x_k = origin + R(t) (x_k(0) - c0),  u_k = X' + omega x (x_k - "
       "origin)\n"
       "linear: X = v (t - t0);  sinusoidal: X = A r(t) sin(w (t - t0) + phi),\n"
       "rotation sinusoidal: theta = Theta r(t) sin(w (t - t0) + phi),\n"
       "r = (1 - cos(pi (t - t0)/T_r))/2 during the ramp T_r, then 1;\n"
       "time_series: X, theta from the file (natural cubic spline)",
       {required(text("object", "", "name of the wall object (geometry /name) to move")),
        choice("translation", "none", {"none", "linear", "sinusoidal", "time_series"},
               "kind of translation X(t) of the centre"),
        vector("velocity", {}, "m/s", "linear: the constant velocity v"),
        vector("amplitude", {}, "m", "sinusoidal: the amplitude vector A (half the stroke)"),
        choice("rotation", "constant", {"constant", "sinusoidal", "time_series"},
               "kind of rotation about the centre: constant angular velocity (default 0), a "
               "sinusoidal angle, or an angle read from the file"),
        rotation("angular_velocity", "rad/s",
                 "constant rotation: the angular velocity, a number in 2D (about z, "
                 "counter-clockwise positive), (x, y, z) in 3D; default 0"),
        number("angle_amplitude", 0, "rad",
               "sinusoidal rotation: the amplitude Theta of the angle (counter-clockwise "
               "positive about the axis)",
               -10, 10),
        vector("axis", {}, "-",
               "3D, sinusoidal or time_series rotation: the axis (default z); not in 2D"),
        number("period", 0, "s", "sinusoidal: the period T (of translation and rotation)", 0, 1e6),
        number("phase", 0, "rad", "sinusoidal: the phase phi", -100, 100),
        number("ramp_time", 0, "s", "sinusoidal: the cosine ramp duration T_r (0: none)", 0, 1e6),
        text("file", "",
             "time_series: CSV file (relative to the scene file) with a header row naming "
             "its columns: t (s, from t0, increasing), x, y (, z) (m, displacement of the "
             "centre) for a time_series translation, angle (rad) for a time_series rotation; "
             "lines starting with # are comments; before the first and after the last "
             "time the first and last rows hold"),
        vector("centre", {}, "m", "centre of rotation at t0 (default: origin)"),
        number("start_time", 0, "s", "the motion starts at t0; at rest before", 0, 1e9)}});
}
