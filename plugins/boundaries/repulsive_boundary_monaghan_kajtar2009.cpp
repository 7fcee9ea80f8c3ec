// Repulsive boundary force of Monaghan & Kajtar (2009) from wall particles.
#include <algorithm>
#include <cmath>

#include "boundaries.hpp"
#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "wall_objects.hpp"

namespace flumen {
namespace {

// a_a += sum_k (K/beta) x_ak / (r_ak (r_ak - d)) Phi(r_ak) 2 m_k/(m_a + m_k) over wall
// particles k (Monaghan & Kajtar 2009, eq. 3.1; with d = 0 the original 1/r^2 form,
// d > 0 the variant of Valizadeh & Monaghan 2015; r - d clipped at 0.01 dp), with
// Phi(r) = 1.8 (1 - q/2)^4 (1 + 2q), q = r/h (GPUSPH MKForce; docs/physics/boundaries.md 5a
// (Monaghan & Kajtar)), beta = dp / (wall particle spacing) = 1 for the lattice walls, and K = g
// H_max by default (GPUSPH MK_K). The walls take no part in the SPH sums (the component declares
// it: SetupContext::declare_walls). Wall state is set to p = 0, rho = rho0. Wall normals turn with
// their object's rigid motion (boundaries::WallObjectMotion). "form": "kos1999" is instead the
// normal force of Monaghan & Kos (1999) with a tangential factor (pysph MonaghanBoundaryForce;
// docs/physics/boundaries.md 5a (Monaghan & Kos)): with n_k the wall normal of wall particle k (of
// the nearest face of its object), y = x_ik . n_k > 0, x = |x_ik - y n_k| < dp, q = y/h,
//   a_i += m_k/(m_i + m_k) Gamma(q) (1 - x/dp) (0.02 c0^2 / y) n_k,
//   Gamma = 2/3 (q <= 2/3), 2q(1 - 0.75q) (q <= 1), (2 - q)^2/2 (q <= 2), 0 beyond.
template <int D>
class RepulsiveBoundaryMonaghanKajtar2009 final : public Component<D> {
 public:
  explicit RepulsiveBoundaryMonaghanKajtar2009(const Parameters& p)
      : k_(p.number("strength")),
        d_(p.number("offset")),
        kos_(p.string("form") == "kos1999"),
        force_interval_(p.number("force_interval")),
        no_slip_(p.string("viscosity") == "no_slip") {}
  void setup(SetupContext<D>& s) override {
    boundaries::add_wall_rest_state(s);
    // The wall particles are not SPH neighbours of the fluid; the force is the wall.
    // With rigid bodies it also gives the reaction of its force on each wall particle.
    loads_ = s.fluid_force().active;
    s.declare_walls({.particles_in_sums = false,
                     .viscous_wall_particles = no_slip_,
                     .writes_fluid_force = loads_});
    const auto& c = s.constants();
    h_ = c.smoothing_length;
    dp_ = c.spacing;
    const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] +
                               c.gravity[2] * c.gravity[2]);
    if (k_ <= 0) k_ = g * c.fluid_height;
    if (!(k_ > 0))
      throw InputError("/strength: no gravity or fluid height to choose K = g H; set strength");
    c0_ = s.eos().reference_sound_speed();
    if (kos_) assign_normals(s);
    for (const auto& surface : s.wall_surfaces())
      objects_ = std::max<std::size_t>(objects_, surface.group + 1);
    motion_.initialise(s);
    auto st = s.add_stage({.name = "repulsive_wall_force", .phase = Phase::rates});
    declare_reads(st, kos_);
    a_ = st.accumulates(field::acceleration, kFluid);
    if (loads_) {
      load_ = st.accumulates(s.fluid_force().field, kWall);
      s.add_fluid_force_writer();
    }
    st.run([this](StepContext<D>& c) { run(c); });
    if (force_interval_ > 0) {
      const auto columns = boundaries::force_columns(s.wall_surfaces(), force_groups_);
      probe_ = s.add_probe_output("repulsive_wall_forces", columns);
      auto forces = s.add_stage({.name = "repulsive_wall_forces", .phase = Phase::observe});
      declare_reads(forces, true);
      forces.run([this](StepContext<D>& c) { write_forces(c); });
    }
  }

  void save_state(ComponentState& state) const override { clock_.save(state, "next_sample"); }
  void restore_state(const ComponentState& state) override { clock_.restore(state, "next_sample"); }

 private:
  // The fields both stages read; wall normals and the object motion for the Kos form.
  // The force needs the objects' rotation (Kos form); the force probe their centroids.
  void declare_reads(StageBuilder<D>& st, bool motion) {
    x_ = st.reads(field::position);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    group_ = st.reads(field::group);
    if (kos_) normals_ = st.reads(normal_);
    if (motion) motion_.declare_reads(st);
  }
  // Normal of each wall particle: that of the nearest face of its object (t = 0).
  void assign_normals(SetupContext<D>& s) {
    auto& P = s.particles();
    normal_ = P.add_vector("wall_normal", s.component_name());
    auto n = P.vector(normal_);
    const auto x = P.position();
    const auto kind = P.kind();
    const auto group = P.group();
    for (std::size_t i = 0; i < P.size(); ++i) {
      n[i].setZero();
      if (kind[i] != kWall) continue;
      double best = INFINITY;
      for (const auto& surface : s.wall_surfaces()) {
        if (surface.group != group[i]) continue;
        for (const auto& f : surface.faces) {
          // Distance to the face's bounding region, approximated by the plane distance
          // plus the distance of the foot outside the face's bounding box.
          const double d = std::abs((x[i] - f.vertex[0]).dot(f.normal));
          const Vec<D> foot = x[i] - (x[i] - f.vertex[0]).dot(f.normal) * f.normal;
          Vec<D> lo = f.vertex[0], hi = f.vertex[0];
          for (int k = 1; k < f.vertex_count; ++k)
            lo = lo.cwiseMin(f.vertex[k]), hi = hi.cwiseMax(f.vertex[k]);
          const double out = (foot - hi).cwiseMax(lo - foot).cwiseMax(Vec<D>::Zero()).norm();
          const double dist = std::hypot(d, out);
          if (dist < best) best = dist, n[i] = f.normal;
        }
      }
    }
  }
  static double kos_gamma(double q) {
    if (q <= 0 || q >= 2) return 0;
    if (q <= 2.0 / 3.0) return 2.0 / 3.0;
    if (q <= 1) return 2 * q * (1 - 0.75 * q);
    return 0.5 * (2 - q) * (2 - q);
  }
  // Acceleration of fluid particle i from wall particle k (x_ik = x_i - x_k).
  Vec<D> pair_acceleration(double mi, double mk, const Vec<D>& xik, const Vec<D>& n) const {
    if (kos_) {
      const double y = xik.dot(n), t = (xik - y * n).norm();
      if (y <= 0 || t >= dp_) return Vec<D>::Zero();
      return (mk / (mi + mk) * kos_gamma(y / h_) * (1 - t / dp_) * 0.02 * c0_ * c0_ / y) * n;
    }
    const double r = xik.norm();
    if (r >= 2 * h_ || r <= 0) return Vec<D>::Zero();
    const double s = r / h_, t = 1 - 0.5 * s;
    const double phi = 1.8 * t * t * t * t * (1 + 2 * s);
    const double gap = std::max(r - d_, 0.01 * dp_);
    return (k_ * phi * 2 * mk / (mi + mk) / (r * gap)) * xik;
  }
  // The wall normal of wall particle k now: its normal at t = 0 turned with its object.
  Vec<D> normal(std::span<const Vec<D>> normals, std::span<const std::uint32_t> group,
                std::uint32_t k) const {
    return kos_ ? motion_.rotate(group[k], normals[k]) : Vec<D>::Zero();
  }
  void run(StepContext<D>& c) {
    const auto x = c[x_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto group = c[group_];
    const auto a = c[a_];
    const auto& nl = c.neighbours;
    if (kos_) motion_.update(c);
    const auto normals = kos_ ? c[normals_] : std::span<const Vec<D>>();
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      Vec<D> sum = Vec<D>::Zero();
      for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
        const std::uint32_t k = nl.j[q];
        if (kind[k] != kWall) continue;
        sum += pair_acceleration(m[i], m[k], nl.displacement(x, i, q), normal(normals, group, k));
      }
      a[i] += sum;
    });
    if (!loads_) return;
    // The reaction on each wall particle k: -sum_f m_f a_fk over its fluid neighbours (a
    // wall row holds only fluid particles; x_fk = -x_kf).
    const auto load = c[load_];
    for_each_particle(c.size(), [&](std::size_t k) {
      if (kind[k] != kWall) return;
      Vec<D> sum = Vec<D>::Zero();
      const Vec<D> nk = normal(normals, group, k);
      for (std::size_t q = nl.begin(k); q < nl.end(k); ++q) {
        const std::uint32_t f = nl.j[q];
        if (kind[f] != kFluid) continue;
        sum -= m[f] * pair_acceleration(m[f], m[k], Vec<D>(-nl.displacement(x, k, q)), nk);
      }
      load[k] += sum;
    });
  }
  // Force of the fluid on each wall object: the reactions -m_i a_ik, applied at the
  // wall particles k; torque about the object's centroid.
  void write_forces(StepContext<D>& c) {
    if (!clock_.due(c.time)) return;
    const auto x = c[x_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto group = c[group_];
    const auto& nl = c.neighbours;
    motion_.update(c);
    const auto normals = kos_ ? c[normals_] : std::span<const Vec<D>>();
    boundaries::ObjectLoads<D> loads(motion_.centres());
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
        const std::uint32_t k = nl.j[q];
        if (kind[k] != kWall || group[k] >= objects_) continue;
        const Vec<D> f = -m[i] * pair_acceleration(m[i], m[k], nl.displacement(x, i, q),
                                                   normal(normals, group, k));
        loads.add(group[k], f, x[k]);
      }
    }
    c.write_probe(probe_, loads.row(force_groups_));
  }
  bool loads_ = false;  // rigid bodies ask for the fluid force on the wall particles
  Writing<VectorField> load_;
  double k_, d_;
  bool kos_;
  double force_interval_;
  bool no_slip_;
  double h_ = 0, dp_ = 0, c0_ = 0;
  VectorField normal_;
  boundaries::WallObjectMotion<D> motion_;
  std::size_t objects_ = 0;
  std::vector<std::uint32_t> force_groups_;
  SampleClock clock_{force_interval_};
  int probe_ = -1;
  Reading<VectorField> x_, normals_;
  Reading<ScalarField> m_;
  Reading<KindColumn> kind_;
  Reading<GroupColumn> group_;
  Writing<VectorField> a_;
};

}  // namespace

namespace boundaries {

void register_repulsive(Registry& registry) {
  registry.add_component<RepulsiveBoundaryMonaghanKajtar2009>(
      {"boundary.repulsive",
       "boundary",
       "repulsive force from wall particles (Monaghan & Kajtar 2009, or Monaghan & Kos 1999); "
       "walls excluded from SPH sums",
       "Monaghan & Kajtar (2009) CPC 180:1811, eq. 3.1; Monaghan & Kos (1999) J. Waterw. Port "
       "Coastal Ocean Eng. 125:145; docs/physics/boundaries.md 5a",
       "kajtar2009: a_i += sum_k (K/beta) x_ik / (r_ik (r_ik - d)) Phi(r_ik) 2 m_k/(m_i + m_k)\n"
       "            Phi = 1.8 (1 - q/2)^4 (1 + 2q),  K = g H_max by default\n"
       "kos1999:    a_i += m_k/(m_i + m_k) Gamma(y/h) (1 - x/dp) (0.02 c0^2 / y) n_k,\n"
       "            Gamma = 2/3 (q <= 2/3), 2q (1 - 0.75q) (q <= 1), (2 - q)^2/2 (q <= 2)",
       {choice("form", "kajtar2009", {"kajtar2009", "kos1999"},
               "kajtar2009: radial force K/beta x/(r (r - d)) Phi(r); kos1999: normal force with "
               "a tangential factor, 0.02 c0^2 / y"),
        number("strength", 0, "m^2/s^2", "K of the force; 0: g H_max", 0, 1e9),
        wall_viscosity("no_slip",
                       "no_slip: viscous terms act between fluid and the wall particles at the "
                       "wall velocity; free_slip: not"),
        number("offset", 0, "m", "d in x/(r (r - d)); 0: the original 1/r^2 form", 0, 1),
        number("force_interval", 0, "s",
               "write probes/repulsive_wall_forces.csv (force, and torque about the centroid, "
               "on each wall object) at this interval; 0: off",
               0, 1e9)}});
}

}  // namespace boundaries
}  // namespace flumen
