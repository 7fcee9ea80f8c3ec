// A floating or sinking rigid body: a wall object moved by the fluid force on its wall
// particles, gravity and contact (docs/physics/coupling.md 7).
#include <cmath>
#include <string>
#include <vector>

#include "face_contact.hpp"
#include "flumen/error.hpp"
#include "flumen/registry.hpp"
#include "flumen/sample_clock.hpp"
#include "rigid_body_dynamics.hpp"

namespace flumen {
namespace {

using bodies::Freedom;

Eigen::Vector3d lift(const Vec<2>& v) {
  return {v.x(), v.y(), 0};
}
Eigen::Vector3d lift(const Vec<3>& v) {
  return v;
}
template <int D>
Vec<D> drop(const Eigen::Vector3d& v) {
  return v.template head<D>();
}

std::string to_text(const Eigen::Vector3d& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) +
         ")";
}

Freedom freedom_of(const std::string& s) {
  return s == "heave" ? Freedom::heave : s == "planar" ? Freedom::planar : Freedom::free;
}

// One rigid body (docs/physics/coupling.md 7.2, 7.3):
//   F = sum_k f_k + F_contact + M g,  T = sum_k (x_k - X) x f_k + T_contact,
// f_k the fluid force on its wall particle k (the exact reaction of the pair terms, as
// DualSPHysics sums it in FtPartsSumAce), then M dV/dt = F, I_w dw/dt = T - w x I_w w,
// advanced by the scene's integrator with the fluid's drifts and kicks (an Integrand), and
// the object's wall particles placed at x_k = X + R r_k, u_k = V + w x (x_k - X) by the
// core. Contact with every other wall object: a spring-dashpot between each of the body's
// wall particles and each face of another object (its fluid-side surface, where it is
// now) that the particle is closer to than r_c (dp/2: the particle's cell touches it),
//   f_n = max(k_n (r_c - d) - c_n v_n, 0) n,  f_t = -c_n v_t, |f_t| <= mu f_n,
// d the particle's distance from the face along its normal n, v its velocity relative to
// the face. Faces, not the other object's particles, so that a flat bed is flat.
template <int D>
class RigidBody final : public Component<D> {
 public:
  explicit RigidBody(const Parameters& p)
      : object_(p.string("object")),
        probe_name_(p.string("probe")),
        density_(p.number("density")),
        mass_(p.number("mass")),
        centre_(p.vector("centre_of_mass")),
        inertia_(p.vector("inertia")),
        velocity_(p.vector("velocity")),
        angular_velocity_(p.vector("angular_velocity")),
        freedom_(freedom_of(p.string("dof"))),
        stiffness_(p.number("contact_stiffness")),
        damping_ratio_(p.number("contact_damping_ratio")),
        friction_(p.number("contact_friction")),
        contact_distance_(p.number("contact_distance")),
        release_(p.number("release_time")),
        interval_(p.number("interval")) {}

  void setup(SetupContext<D>& s) override {
    if (density_ > 0 && mass_ > 0)
      throw InputError("/mass: give the body's density or its mass, not both");
    if (!(density_ > 0) && !(mass_ > 0))
      throw InputError("/density: give the body's density (kg/m^3) or its mass (kg; kg/m in 2D)");
    group_ = s.object_index(object_);
    // The wall method is set up after the bodies: the core checks that it gives the
    // fluid force on wall particles.
    const double dp = s.constants().spacing;
    mass_properties(s, dp);
    force_ = s.request_fluid_force(group_);
    object_loads_ = s.fluid_force().object_loads;
    const double g = std::sqrt(s.constants().template gravity_vector<D>().squaredNorm());
    gravity_ = lift(s.constants().template gravity_vector<D>());
    // Default stiffness: the body's weight carried by sqrt(n) particles of its smallest face
    // (n particles) at an overlap of 0.01 dp; the dashpot at ratio zeta of the critical
    // damping of that face's mode.
    if (contact_distance_ <= 0) contact_distance_ = 0.5 * dp;
    if (stiffness_ <= 0)
      stiffness_ = body_.mass * (g > 0 ? g : 9.81) / (std::sqrt(face_min_) * 0.01 * dp);
    dashpot_ = 2 * damping_ratio_ * std::sqrt(stiffness_ * body_.mass / face_min_);
    const double contact_rate = std::sqrt(stiffness_ * face_max_ / body_.mass);
    // One radian of the stiffest contact mode per 1/CFL steps: dt <= CFL / omega_c.
    s.add_time_step_limit("contact",
                          [contact_rate](const ParticleStore<D>&) { return 1.0 / contact_rate; });

    // Initial state.
    state_.centre = lift(centre0_);
    if (!velocity_.empty()) {
      if (static_cast<int>(velocity_.size()) != D)
        throw InputError("/velocity: expected " + std::to_string(D) + " numbers");
      for (int k = 0; k < D; ++k) state_.velocity[k] = velocity_[k];
    }
    if (angular_velocity_.size() == 1) state_.angular_velocity.z() = angular_velocity_[0];
    if (angular_velocity_.size() == 3)
      state_.angular_velocity = {angular_velocity_[0], angular_velocity_[1], angular_velocity_[2]};
    bodies::constrain(state_, freedom_, D);
    held_ = release_ > 0;

    s.add_integrand({.save = [this] { saved_ = state_; },
                     .restore = [this] { state_ = saved_; },
                     .drift =
                         [this](double dt) {
                           if (!held_) bodies::drift(state_, dt);
                         },
                     .kick =
                         [this](double dt) {
                           if (held_) return;
                           state_.velocity += dt * acceleration_.linear;
                           state_.angular_velocity += dt * acceleration_.angular;
                         }});

    auto pose = s.add_stage({.name = "body_pose:" + object_, .phase = Phase::boundary_motion});
    pose_ = pose.writes_object(group_);
    pose.run([this](StepContext<D>& c) { write_pose(c[pose_]); });

    // Contact: the faces of every other wall object, at t = 0, with a bounding sphere.
    spacing_ = dp;
    for (const auto& surface : s.wall_surfaces()) {
      if (surface.group == group_) continue;
      for (const auto& e : surface.faces) {
        faces_.push_back(e);
        face_group_.push_back(surface.group);
        const Vec<D> centre = e.centroid();
        double r2 = 0;
        for (int v = 0; v < e.vertex_count; ++v)
          r2 = std::max(r2, (e.vertex[v] - centre).squaredNorm());
        face_centre0_.push_back(centre);
        const double reach = std::sqrt(r2) + contact_distance_ + spacing_;
        face_reach2_.push_back(reach * reach);
      }
    }
    faces_now_ = faces_;
    face_centre_ = face_centre0_;

    auto loads = s.add_stage({.name = "body_loads:" + object_, .phase = Phase::coupling});
    objects_ = loads.reads_objects();
    load_ = loads.reads(force_, kWall);
    x_ = loads.reads(field::position);
    u_ = loads.reads(field::velocity);
    kind_ = loads.reads(field::kind);
    groups_ = loads.reads(field::group);
    loads.run([this](StepContext<D>& c) { sum_loads(c); });

    std::vector<std::string> columns;
    for (int k = 0; k < D; ++k) columns.push_back(std::string(1, "xyz"[k]));
    for (int k = 0; k < D; ++k) columns.push_back(std::string("v") + "xyz"[k]);
    if (D == 2) {
      columns.insert(columns.end(), {"angle", "omega"});
    } else {
      columns.insert(columns.end(),
                     {"qw", "qx", "qy", "qz", "roll", "pitch", "yaw", "wx", "wy", "wz"});
    }
    for (int k = 0; k < D; ++k) columns.push_back(std::string("f") + "xyz"[k]);
    if (D == 2) columns.push_back("tz");
    if (D == 3) columns.insert(columns.end(), {"tx", "ty", "tz"});
    for (int k = 0; k < D; ++k) columns.push_back(std::string("contact_f") + "xyz"[k]);
    probe_ = s.add_probe_output(probe_name_.empty() ? "body_" + object_ : probe_name_, columns);
    auto out = s.add_stage({.name = "body_probe:" + object_, .phase = Phase::observe});
    out.run([this](StepContext<D>& c) {
      if (!clock_.due(c.time)) return;
      const auto row = probe_row();
      c.write_probe(probe_, row);
    });
    s.add_summary_figure("mass_kg", [this] { return body_.mass; });
    s.add_summary_figure("max_contact_overlap_m", [this] { return max_overlap_; });
  }

  void save_state(ComponentState& st) const override {
    auto put3 = [&](const char* key, const Eigen::Vector3d& v) {
      st.put(key, std::span<const double>(v.data(), 3));
    };
    put3("centre", state_.centre);
    put3("velocity", state_.velocity);
    put3("angular_velocity", state_.angular_velocity);
    const double q[4] = {state_.orientation.w(), state_.orientation.x(), state_.orientation.y(),
                         state_.orientation.z()};
    st.put("orientation", std::span<const double>(q, 4));
    st.put("angle", state_.angle);
    put3("acceleration", acceleration_.linear);
    put3("angular_acceleration", acceleration_.angular);
    put3("fluid_force", fluid_force_);
    put3("fluid_torque", fluid_torque_);
    put3("contact_force", contact_force_);
    st.put("held", held_ ? 1.0 : 0.0);
    st.put("max_overlap", max_overlap_);
    clock_.save(st, "next_sample");
  }
  void restore_state(const ComponentState& st) override {
    auto get3 = [&](const char* key) {
      const auto& v = st.numbers(key);
      return Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
    };
    state_.centre = get3("centre");
    state_.velocity = get3("velocity");
    state_.angular_velocity = get3("angular_velocity");
    const auto& q = st.numbers("orientation");
    state_.orientation = Eigen::Quaterniond(q.at(0), q.at(1), q.at(2), q.at(3));
    state_.angle = st.number("angle");
    acceleration_.linear = get3("acceleration");
    acceleration_.angular = get3("angular_acceleration");
    fluid_force_ = get3("fluid_force");
    fluid_torque_ = get3("fluid_torque");
    contact_force_ = get3("contact_force");
    held_ = st.number("held") != 0;
    max_overlap_ = st.number("max_overlap");
    clock_.restore(st, "next_sample");
  }

 private:
  // Mass, centre and inertia from the object's particles, each the centre of a cell of
  // dp^D (a filled wall_block): M = rho_b N dp^D (or the given mass), the centre their
  // centroid, I = sum_k (M/N) (|r_k|^2 1 - r_k r_k^T) + M dp^2/6 1 (the cells' own
  // inertia, so that a block's is exact).
  void mass_properties(SetupContext<D>& s, double dp) {
    const auto& P = s.particles();
    const auto x = P.position();
    const auto kind = P.kind();
    const auto group = P.group();
    std::vector<Eigen::Vector3d> r;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (group[i] != group_) continue;
      if (kind[i] != kWall)
        throw InputError("/object: '" + object_ +
                         "' holds fluid particles; a body is a wall object");
      r.push_back(lift(x[i]));
    }
    if (r.empty()) throw InputError("/object: '" + object_ + "' has no particles");
    const double n = double(r.size());
    body_.mass = mass_ > 0 ? mass_ : density_ * n * std::pow(dp, D);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : r) c += p;
    c /= n;
    if (!centre_.empty()) {
      if (static_cast<int>(centre_.size()) != D)
        throw InputError("/centre_of_mass: expected " + std::to_string(D) + " numbers");
      c.setZero();
      for (int k = 0; k < D; ++k) c[k] = centre_[k];
    }
    centre0_ = drop<D>(c);
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    Eigen::Vector3d lo = r[0], hi = r[0];
    for (const auto& p : r) {
      const Eigen::Vector3d q = p - c;
      I += (body_.mass / n) * (q.squaredNorm() * Eigen::Matrix3d::Identity() - q * q.transpose());
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    I += body_.mass * dp * dp / 6 * Eigen::Matrix3d::Identity();
    if (D == 2) {  // only I_zz is used; keep the others finite
      I(0, 0) = I(1, 1) = I(2, 2);
      I(0, 1) = I(1, 0) = I(0, 2) = I(2, 0) = I(1, 2) = I(2, 1) = 0;
    }
    if (!inertia_.empty()) {
      if (D == 2 && inertia_.size() != 1)
        throw InputError("/inertia: a 2D body takes one number, I_zz about its centre of mass");
      if (D == 3 && inertia_.size() != 3 && inertia_.size() != 9)
        throw InputError(
            "/inertia: a 3D body takes 3 numbers (principal moments along x, y, "
            "z) or 9 (the tensor, row by row)");
      I.setZero();
      if (inertia_.size() == 1) I.diagonal().setConstant(inertia_[0]);
      if (inertia_.size() == 3)
        I.diagonal() = Eigen::Vector3d(inertia_[0], inertia_[1], inertia_[2]);
      if (inertia_.size() == 9)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) I(a, b) = inertia_[3 * a + b];
      if (!(I.diagonal().minCoeff() > 0))
        throw InputError("/inertia: the moments of inertia must be positive");
    }
    body_.inertia = I;
    // The particle counts on the smallest and largest faces of the bounding box.
    double cells_max = 1, cells_min = 1e300;
    for (int k = 0; k < D; ++k) {
      const double cells = std::round((hi[k] - lo[k]) / dp) + 1;
      cells_max = std::max(cells_max, cells), cells_min = std::min(cells_min, cells);
    }
    face_min_ = std::max(1.0, n / cells_max);
    face_max_ = std::max(1.0, n / cells_min);
  }

  void write_pose(ObjectState<D>& o) const {
    o.origin0 = centre0_;
    o.origin = drop<D>(state_.centre);
    o.rotation = state_.orientation.toRotationMatrix().template topLeftCorner<D, D>();
    o.velocity = drop<D>(state_.velocity);
    o.acceleration = drop<D>(acceleration_.linear);
    if constexpr (D == 2) {
      o.angular_velocity[0] = state_.angular_velocity.z();
      o.angular_acceleration[0] = acceleration_.angular.z();
    } else {
      o.angular_velocity = state_.angular_velocity;
      o.angular_acceleration = acceleration_.angular;
    }
  }

  // The loads of this rate evaluation, and the accelerations the next kick uses. Sums in
  // particle order, one thread: the same bits for any thread count.
  void sum_loads(StepContext<D>& c) {
    if (c.terms == RateTerms::density_rate) return;  // no forces in this evaluation
    held_ = c.time < release_;
    const auto f = c[load_];
    const auto x = c[x_];
    const auto u = c[u_];
    const auto kind = c[kind_];
    const auto group = c[groups_];
    const Eigen::Vector3d X = state_.centre;
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), T = Eigen::Vector3d::Zero();
    Eigen::Vector3d Fc = Eigen::Vector3d::Zero(), Tc = Eigen::Vector3d::Zero();
    // The faces of the other wall objects, where they are now.
    const auto objects = c[objects_];
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const ObjectState<D>& o = objects[face_group_[f]];
      WallElement<D>& e = faces_now_[f];
      e = faces_[f];
      for (int v = 0; v < e.vertex_count; ++v) e.vertex[v] = o.to_world(e.vertex[v]);
      e.normal = o.rotate(e.normal);
      face_centre_[f] = o.to_world(face_centre0_[f]);
    }
    const double rc = contact_distance_, margin = 0.5 * spacing_;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (group[k] != group_ || kind[k] != kWall) continue;
      const Eigen::Vector3d fk = lift(f[k]), rk = lift(x[k]) - X;
      F += fk;
      T += rk.cross(fk);
      for (std::size_t q = 0; q < faces_now_.size(); ++q) {
        if ((x[k] - face_centre_[q]).squaredNorm() > face_reach2_[q]) continue;
        const WallElement<D>& e = faces_now_[q];
        // Over the face, and within r_c of it on the fluid side or less than one spacing
        // behind it (further behind is the far side of a thin wall).
        double d = 0;
        if (!bodies::over_face(e, x[k], margin, d) || !(d < rc) || d < -spacing_) continue;
        const ObjectState<D>& o = objects[face_group_[q]];
        const Eigen::Vector3d n = lift(e.normal);
        const Eigen::Vector3d v = lift(Vec<D>(u[k] - o.velocity_at(x[k])));
        const double vn = v.dot(n), overlap = rc - d;
        max_overlap_ = std::max(max_overlap_, overlap);
        const double fn = std::max(stiffness_ * overlap - dashpot_ * vn, 0.0);
        Eigen::Vector3d ft = -dashpot_ * (v - vn * n);
        const double ft_norm = ft.norm();
        if (ft_norm > friction_ * fn) ft *= friction_ * fn / ft_norm;
        const Eigen::Vector3d fc = fn * n + ft;
        Fc += fc;
        Tc += rk.cross(fc);
      }
    }
    // The resultant a surface wall method (ghost, semi-analytic) gives instead, its torque
    // moved from the origin to X: T_X = T_0 - X x F.
    const ObjectLoad& load = (*object_loads_)[group_];
    const Eigen::Map<const Eigen::Vector3d> Fo(load.force), To(load.torque);
    F += Fo;
    T += To - X.cross(Fo);
    if (!(F.allFinite() && T.allFinite() && Fc.allFinite() && state_.centre.allFinite() &&
          state_.velocity.allFinite() && state_.angular_velocity.allFinite()))
      throw SimulationError("body '" + object_ +
                            "': non-finite load or state at t = " + std::to_string(c.time) +
                            " s (fluid force " + to_text(F) + ", contact " + to_text(Fc) +
                            ", centre " + to_text(state_.centre) + ")");
    fluid_force_ = F, fluid_torque_ = T, contact_force_ = Fc;
    acceleration_ = held_ ? bodies::BodyAccelerations{}
                          : bodies::newton_euler(body_, state_, F + Fc + body_.mass * gravity_,
                                                 T + Tc, freedom_, D);
  }

  std::vector<double> probe_row() const {
    std::vector<double> row;
    for (int k = 0; k < D; ++k) row.push_back(state_.centre[k]);
    for (int k = 0; k < D; ++k) row.push_back(state_.velocity[k]);
    if constexpr (D == 2) {
      row.push_back(state_.angle);
      row.push_back(state_.angular_velocity.z());
    } else {
      const auto& q = state_.orientation;
      row.insert(row.end(), {q.w(), q.x(), q.y(), q.z()});
      const Eigen::Vector3d e = bodies::roll_pitch_yaw(q);
      row.insert(row.end(), {e[0], e[1], e[2]});
      for (int k = 0; k < 3; ++k) row.push_back(state_.angular_velocity[k]);
    }
    for (int k = 0; k < D; ++k) row.push_back(fluid_force_[k]);
    if (D == 2) row.push_back(fluid_torque_.z());
    if (D == 3)
      for (int k = 0; k < 3; ++k) row.push_back(fluid_torque_[k]);
    for (int k = 0; k < D; ++k) row.push_back(contact_force_[k]);
    return row;
  }

  std::string object_, probe_name_;
  double density_, mass_;
  std::vector<double> centre_, inertia_, velocity_, angular_velocity_;
  Freedom freedom_;
  double stiffness_, damping_ratio_, friction_, contact_distance_, release_, interval_;
  double dashpot_ = 0, face_min_ = 1, face_max_ = 1, max_overlap_ = 0;
  std::uint32_t group_ = 0;
  bodies::MassProperties body_;
  Vec<D> centre0_ = Vec<D>::Zero();
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  bodies::RigidBodyState state_, saved_;
  bodies::BodyAccelerations acceleration_;
  Eigen::Vector3d fluid_force_ = Eigen::Vector3d::Zero(), fluid_torque_ = Eigen::Vector3d::Zero(),
                  contact_force_ = Eigen::Vector3d::Zero();
  bool held_ = false;
  VectorField force_{};
  const std::vector<ObjectLoad>* object_loads_ = nullptr;
  Writing<ObjectEntry> pose_;
  Reading<VectorField> load_, x_, u_;
  Reading<KindColumn> kind_;
  Reading<GroupColumn> groups_;
  Reading<ObjectTable> objects_;
  // The other wall objects' faces at t = 0 and now, their groups, centres and reach^2.
  std::vector<WallElement<D>> faces_, faces_now_;
  std::vector<std::uint32_t> face_group_;
  std::vector<Vec<D>> face_centre0_, face_centre_;
  std::vector<double> face_reach2_;
  double spacing_ = 0;
  SampleClock clock_{interval_};
  int probe_ = -1;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_bodies, registry) {
  using namespace flumen;
  registry.add_component<RigidBody>(
      {"body.rigid",
       "rigid_body",
       "a floating or sinking rigid body: a wall object moved by the fluid force on its wall "
       "particles, gravity and contact with the other wall objects",
       "docs/physics/coupling.md 7.2; DualSPHysics floating bodies (Crespo et al. 2015, "
       "FtPartsSumAce, "
       "FtPartsUpdate); docs/physics/coupling.md 7",
       "F = sum_k f_k + F_contact + M g,  T = sum_k (x_k - X) x f_k + T_contact  (f_k: the "
       "reaction of the fluid's pair terms on wall particle k)\n"
       "M dV/dt = F,  I_w dw/dt = T - w x I_w w,  I_w = R I_b R^T,  dq/dt = (0, w) q / 2, "
       "advanced with the integrator's drifts and kicks\n"
       "x_k = X + R (x_k(0) - X(0)),  u_k = V + w x (x_k - X)\n"
       "contact with the faces of the other wall objects, per body particle closer than r_c "
       "to a face (d along its normal n): f_n = max(k_n (r_c - d) - c_n v_n, 0) n, f_t = "
       "-c_n v_t with |f_t| <= mu f_n, c_n = 2 zeta sqrt(k_n M / n_face)",
       {required(text("object", "", "name of the wall object (geometry /name) that is the body")),
        number("density", 0, "kg/m^3",
               "density of the body: M = density x (particle count) dp^D (give this or mass)", 0,
               1e6),
        number("mass", 0, "kg", "mass of the body (kg per metre of span in 2D)", 0, 1e12),
        vector("centre_of_mass", {}, "m", "centre of mass (default: the particles' centroid)"),
        vector("inertia", {}, "kg m^2",
               "moment of inertia about the centre of mass: 2D one number I_zz (per metre of "
               "span); 3D three principal moments along x, y, z or nine (the tensor); default: "
               "from the particles, each a cell of dp^D",
               0),
        choice("dof", "free", {"heave", "planar", "free"},
               "heave: vertical translation only; planar: 2D x, y and rotation about z, 3D x, "
               "z and rotation about y; free: all (2D as planar, 3D six degrees of freedom)"),
        vector("velocity", {}, "m/s", "initial velocity of the centre of mass"),
        rotation("angular_velocity", "rad/s",
                 "initial angular velocity: 2D a number (about z), 3D (x, y, z)"),
        number("release_time", 0, "s",
               "the body is held in place until this time (the fluid settles around it)", 0, 1e9),
        number("contact_stiffness", 0, "N/m",
               "k_n per body particle in contact (N/m per metre of span in 2D); 0: the weight "
               "carried by sqrt(n) particles of the smallest face at an overlap of 0.01 dp",
               0, 1e15),
        number("contact_damping_ratio", 1, "-",
               "zeta: the dashpot c_n as a fraction of the critical damping of a face contact", 0,
               10),
        number("contact_friction", 0.5, "-",
               "mu: the tangential dashpot force is at most mu times the normal force", 0, 10),
        number("contact_distance", 0, "m",
               "r_c: a body particle closer than this to another object's face touches it "
               "(0: dp/2, the particle's cell on the face)",
               0, 10),
        text("probe", "", "name of the probe file probes/<probe>.csv (default body_<object>)"),
        number("interval", 0.01, "s", "sampling interval of the probe file", 0, 1e9)}});
}
