// Prescribed rigid motion of a wall object: translation and rotation as functions of time.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"

namespace flumen {
namespace {

// x_k(t) = c0 + X(t) + R(t) (x_k(0) - c0),  u_k = X'(t) + omega x (x_k - c0 - X),
// a_k = X''(t) + omega x (omega x (x_k - c0 - X)), for t >= t0 (at rest before), with
//   linear:     X = v (t - t0);
//   sinusoidal: X = A r(t) sin(w (t - t0) + phi), w = 2 pi / T, and the ramp
//               r = (1 - cos(pi (t - t0)/T_r))/2 for t - t0 < T_r, 1 after
//               (PHYSICS.md 6: a piston stroke S0 = 2|A|; velocity and acceleration
//               are analytic, never differenced);
//   rotation:   R(t) about c0 + X by the angle |omega| (t - t0) (constant omega).
// Writes position, velocity and acceleration of the object's wall particles.
template <int D>
class PrescribedMotion final : public Component<D> {
 public:
  explicit PrescribedMotion(const Parameters& p)
      : object_(p.string("object")),
        type_(p.string("translation")),
        velocity_(p.vector("velocity")),
        amplitude_(p.vector("amplitude")),
        omega3_(p.vector("angular_velocity")),
        centre_(p.vector("centre")),
        period_(p.number("period")),
        phase_(p.number("phase")),
        ramp_(p.number("ramp_time")),
        t0_(p.number("start_time")) {}

  void setup(SetupContext<D>& s) override {
    auto& P = s.particles();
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
    if (type_ == "sinusoidal" && !(period_ > 0))
      throw InputError("/period: a sinusoidal motion needs a period > 0");
    reference_ = P.add_vector(s.instance_field("motion_reference_position"), s.component_name());
    auto x = P.position();
    auto ref = P.vector(reference_);
    std::size_t count = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.group()[i] != group_) continue;
      if (P.kind()[i] != kWall)
        throw InputError("/object: '" + object_ +
                         "' is not a wall object; only walls follow a motion");
      ref[i] = x[i];
      ++count;
    }
    if (count == 0) throw InputError("/object: '" + object_ + "' has no particles");
    // Declared as updates of the wall particles' state (not plain writes) so that the
    // motions of other objects, which set other wall particles, may share the phase.
    auto st = s.add_stage({.name = "motion:" + object_, .phase = Phase::boundary_motion});
    x_ = st.updates(field::position, kWall);
    ref_ = st.reads(reference_);
    group_in_ = st.reads(field::group);
    u_ = st.updates(field::velocity, kWall);
    acc_ = st.updates(field::acceleration, kWall);
    st.run([this](StepContext<D>& c) { run(c); });
  }

 private:
  // Displacement, velocity and acceleration of the translation at time t.
  void translation(double t, Vec<D>& X, Vec<D>& V, Vec<D>& A) const {
    X = V = A = Vec<D>::Zero();
    const double s = t - t0_;
    if (s <= 0) return;
    if (type_ == "linear") {
      X = v_ * s;
      V = v_;
    } else if (type_ == "sinusoidal") {
      const double w = 2 * std::numbers::pi / period_, pi = std::numbers::pi;
      double r = 1, dr = 0, ddr = 0;
      if (ramp_ > 0 && s < ramp_) {
        r = 0.5 * (1 - std::cos(pi * s / ramp_));
        dr = 0.5 * pi / ramp_ * std::sin(pi * s / ramp_);
        ddr = 0.5 * (pi / ramp_) * (pi / ramp_) * std::cos(pi * s / ramp_);
      }
      const double sn = std::sin(w * s + phase_), cs = std::cos(w * s + phase_);
      X = a_ * (r * sn);
      V = a_ * (dr * sn + r * w * cs);
      A = a_ * (ddr * sn + 2 * dr * w * cs - r * w * w * sn);
    }
  }

  void run(StepContext<D>& c) const {
    Vec<D> X, V, A;
    translation(c.time, X, V, A);
    const double s = std::max(0.0, c.time - t0_);
    const Eigen::Vector3d omega(omega3_[0], omega3_[1], omega3_[2]);
    const double angle = omega.norm() * s;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (angle > 0) R = Eigen::AngleAxisd(angle, omega.normalized()).toRotationMatrix();
    const auto x = c[x_];
    const auto u = c[u_];
    const auto acc = c[acc_];
    const auto ref = c[ref_];
    const auto group = c[group_in_];
    for_each_particle(c.size(), [&](std::size_t i) {
      if (group[i] != group_) return;
      Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
      for (int k = 0; k < D; ++k) r0[k] = ref[i][k] - c0_[k];
      const Eigen::Vector3d r = R * r0;
      const Eigen::Vector3d w_r = omega.cross(r), w_w_r = omega.cross(w_r);
      for (int k = 0; k < D; ++k) {
        x[i][k] = c0_[k] + X[k] + r[k];
        u[i][k] = V[k] + w_r[k];
        acc[i][k] = A[k] + w_w_r[k];
      }
    });
  }

  std::string object_, type_;
  std::vector<double> velocity_, amplitude_, omega3_, centre_;
  double period_, phase_, ramp_, t0_;
  Vec<D> v_, a_, c0_;
  std::uint32_t group_ = 0;
  VectorField reference_;
  Writing<VectorField> x_, u_, acc_;
  Reading<VectorField> ref_;
  Reading<GroupColumn> group_in_;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_motions, registry) {
  using namespace flumen;
  registry.add_component<PrescribedMotion>(
      {"motion.prescribed",
       "motion",
       "prescribed rigid motion of a wall object (linear or sinusoidal translation, rotation)",
       "PHYSICS.md 6 (piston X(t) = (S0/2) r(t) sin(wt) with a cosine ramp)",
       "x_k(t) = c0 + X(t) + R(t) (x_k(0) - c0),  u_k = X' + omega x (x_k - c0 - X)\n"
       "linear: X = v (t - t0);  sinusoidal: X = A r(t) sin(w (t - t0) + phi),\n"
       "r = (1 - cos(pi (t - t0)/T_r))/2 during the ramp T_r, then 1",
       {required(text("object", "", "name of the wall object (geometry /name) to move")),
        choice("translation", "none", {"none", "linear", "sinusoidal"}, "kind of translation X(t)"),
        vector("velocity", {}, "m/s", "linear: the constant velocity v"),
        vector("amplitude", {}, "m", "sinusoidal: the amplitude vector A (half the stroke)"),
        number("period", 0, "s", "sinusoidal: the period T", 0, 1e6),
        number("phase", 0, "rad", "sinusoidal: the phase phi", -100, 100),
        number("ramp_time", 0, "s", "sinusoidal: the cosine ramp duration T_r (0: none)", 0, 1e6),
        rotation("angular_velocity", "rad/s",
                 "constant angular velocity: a number in 2D (about z, counter-clockwise "
                 "positive), (x, y, z) in 3D; default 0"),
        vector("centre", {}, "m", "centre of rotation at t0 (default: origin)"),
        number("start_time", 0, "s", "the motion starts at t0; at rest before", 0, 1e9)}});
}
