// Ghost (mirror) particles at planar walls (Libersky et al. 1993; seed slide 44).
#include <algorithm>
#include <bit>
#include <cmath>

#include "boundaries.hpp"
#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "wall_objects.hpp"

namespace flumen {
namespace {

// Every fluid particle j within the support of a planar wall (point x_w, unit normal n
// into the fluid, d_j = (x_j - x_w).n) has a ghost g (Libersky et al. 1993;
// docs/physics/boundaries.md 5b):
//   x_g = x_j - 2 d_j n,  rho_g = rho_j,  m_g = m_j,
//   p_g = p_j - 2 d_j rho_j (g - a_w).n   (hydrostatic correction; off: p_g = p_j),
//   free slip u_g = u_j - 2 [(u_j - u_w).n] n,  no slip u_g = 2 u_w - u_j.
// Ghosts enter the continuity, momentum and artificial-viscosity sums of fluid particle i
// like fluid particles (seed eqs. 31-33) and are never integrated. At a corner between
// perpendicular walls that both cover the foot of particle i (a box corner), the single
// reflections and their compositions are used; where only a nearby wall's extension is
// within reach (a re-entrant corner), only the reflection in the nearest wall. Ghosts
// are not stored: reflection is an isometry, so the ghosts near i are the reflections of
// the fluid particles near the mirror image of i, found in the core's cell bins.
template <int D>
class GhostBoundaryLibersky1993 final : public Component<D> {
 public:
  explicit GhostBoundaryLibersky1993(const Parameters& p)
      : no_slip_(p.string("viscosity") == "no_slip"),
        hydrostatic_(p.boolean("hydrostatic_pressure")),
        alpha_(p.number("alpha")),
        beta_(p.number("beta")),
        force_interval_(p.number("force_interval")) {}

  void setup(SetupContext<D>& s) override {
    // The marker particles take no part in the fluid's sums: the ghosts are the wall.
    const auto index =
        boundaries::setup_surface_walls(s, "boundary.ghost", "mirrors fluid at walls");
    const auto& c = s.constants();
    h_ = c.smoothing_length;
    dp_ = c.spacing;
    support_ = c.support_radius;
    g_ = c.template gravity_vector<D>();
    c0_ = s.eos().reference_sound_speed();
    for (std::size_t f = 0; f < index.faces.size(); ++f)
      add_to_plane(index.faces[f], index.group[f]);
    motion_.initialise(s);
    if (planes_.size() > 31)
      throw InputError("boundary.ghost handles at most 31 planar wall faces; the scene has " +
                       std::to_string(planes_.size()));
    names_ = index.names;
    // Ghosts give no normal force as d -> 0 (x_ig and u_ig . x_ig vanish with d), so a
    // particle that reaches a wall in a fast, thin layer can cross it: such particles are
    // reflected back (position and normal velocity relative to the wall), and counted.
    crossings_probe_ = s.add_probe_output("ghost_wall_crossings", {"reflected_total"});
    // The reflection needs the objects' pose and velocity only.
    auto reflection = s.add_stage({.name = "ghost_wall_reflection", .phase = Phase::post_step});
    x_out_ = reflection.updates(field::position);
    u_out_ = reflection.updates(field::velocity);
    kind_ = reflection.reads(field::kind);
    motion_.declare_reads(reflection);
    reflection.run([this](StepContext<D>& c) { reflect_crossings(c); });
    auto st = s.add_stage({.name = "ghost_particles", .phase = Phase::rates});
    declare_reads(st);
    a_ = st.accumulates(field::acceleration, kFluid);
    drho_ = st.accumulates(field::density_rate);
    reactions_.initialise(s, st);  // the load of the rigid bodies
    st.run([this](StepContext<D>& c) { run(c); });
    if (force_interval_ > 0) {
      const auto columns = boundaries::force_columns(s.wall_surfaces(), force_groups_);
      probe_ = s.add_probe_output("ghost_wall_forces", columns);
      auto forces = s.add_stage({.name = "ghost_wall_forces", .phase = Phase::observe});
      declare_reads(forces);
      forces.run([this](StepContext<D>& c) { write_forces(c); });
    }
  }

  void save_state(ComponentState& state) const override { state.put("reflected", reflected_); }
  void restore_state(const ComponentState& state) override {
    reflected_ = state.integer("reflected");
  }

 private:
  struct Plane {
    Vec<D> normal0;
    double offset0;  // n.x on the wall at t = 0
    Vec<D> lo, hi;   // extent of the elements at t = 0
    std::uint32_t group;
    Vec<D> normal;  // now: normal = R n0, offset = n.x on the wall (refresh_planes)
    double offset;
  };
  // Per-particle scratch, reused between calls (no allocation once grown).
  struct Scratch {
    std::vector<double> r, w, f;
    std::vector<Vec<D>> x_ig, u_ig;
    std::vector<double> mass, pressure, density;
    std::vector<int> op;
  };

  // What the ghost sum and the force probe read: the fluid state, the object motion.
  void declare_reads(StageBuilder<D>& st) {
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    p_ = st.reads(field::pressure);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    motion_.declare_reads(st);  // the ghost pressure uses the wall's acceleration
  }

  void add_to_plane(const WallElement<D>& e, std::uint32_t group) {
    const double offset = e.normal.dot(e.vertex[0]);
    Vec<D> lo = e.vertex[0], hi = e.vertex[0];
    for (int k = 1; k < e.vertex_count; ++k)
      lo = lo.cwiseMin(e.vertex[k]), hi = hi.cwiseMax(e.vertex[k]);
    for (auto& p : planes_)
      if (p.group == group && p.normal0.dot(e.normal) > 1 - 1e-9 &&
          std::abs(p.offset0 - offset) < 1e-9 * (1 + std::abs(offset))) {
        p.lo = p.lo.cwiseMin(lo), p.hi = p.hi.cwiseMax(hi);
        return;
      }
    planes_.push_back({e.normal, offset, lo, hi, group, e.normal, offset});
  }

  // Places the planes with their objects' motion: n = R n0 and, from
  // d = n0.(c0 + R^T (x - c)) - offset0, offset = offset0 + n.c - n0.c0.
  void refresh_planes(const StepContext<D>& c) {
    motion_.update(c);
    for (Plane& p : planes_) {
      p.normal = motion_.rotate(p.group, p.normal0);
      const Vec<D> c0 = motion_.to_reference(p.group, Vec<D>::Zero());
      // offset = n.x_w for a wall point x_w = to_world(X_w) with n0.X_w = offset0.
      p.offset = p.offset0 - p.normal0.dot(c0);
    }
  }

  double distance(const Plane& p, const Vec<D>& x) const { return p.normal.dot(x) - p.offset; }

  // True when the foot of x on plane p (at distance d) lies within the plane's faces.
  bool foot_inside(const Plane& p, const Vec<D>& x, double d, double tolerance) const {
    const Vec<D> foot = motion_.to_reference(p.group, x - d * p.normal);
    return (foot - p.hi).maxCoeff() <= tolerance && (p.lo - foot).maxCoeff() <= tolerance;
  }

  // Walls within about 6 degrees of perpendicular (|n1.n2| < 0.1) form a box corner: a
  // rotating flap and the floor at its hinge stay one. The compositions of reflections
  // are then not exact images (they are for 90 degrees), a small error in the corner.
  static constexpr double kPerpendicular = 0.1;

  // The reflections that give particle i its ghosts: each a set of planes (bit mask).
  int reflections(const Vec<D>& x, int masks[8]) const {
    int strict[3], ns = 0, nearest = -1;
    double nearest_distance = INFINITY;
    for (int k = 0; k < static_cast<int>(planes_.size()); ++k) {
      const Plane& p = planes_[k];
      const double d = distance(p, x);
      if (d <= 0 || d >= support_) continue;
      const Vec<D> foot = motion_.to_reference(p.group, x - d * p.normal);
      const double out = (foot - p.hi).cwiseMax(p.lo - foot).cwiseMax(Vec<D>::Zero()).maxCoeff();
      if (out <= 1e-9 * dp_) {
        bool perpendicular = ns < 3;
        for (int a = 0; a < ns && perpendicular; ++a)
          perpendicular = std::abs(planes_[strict[a]].normal.dot(p.normal)) < kPerpendicular;
        if (perpendicular) strict[ns++] = k;
      } else if (std::hypot(d, out) < std::min(support_, nearest_distance)) {
        nearest = k, nearest_distance = std::hypot(d, out);
      }
    }
    if (ns == 0) {
      if (nearest < 0) return 0;
      masks[0] = 1 << nearest;
      return 1;
    }
    int n = 0;
    for (int m = 1; m < (1 << ns); ++m) {
      int mask = 0;
      for (int a = 0; a < ns; ++a)
        if (m & (1 << a)) mask |= 1 << strict[a];
      masks[n++] = mask;
    }
    return n;
  }

  // Applies the reflections of `mask` to a fluid particle's state; false when the
  // particle lies behind one of the walls (it has no ghost there).
  bool reflect(int mask, Vec<D>& x, Vec<D>& u, double& p, double rho) const {
    for (int k = 0; k < static_cast<int>(planes_.size()); ++k) {
      if (!(mask & (1 << k))) continue;
      const Plane& pl = planes_[k];
      const double d = distance(pl, x);
      if (d <= 0) return false;
      const Vec<D> foot = x - d * pl.normal;
      const Vec<D> uw = motion_.velocity_at(pl.group, foot);
      x -= (2 * d) * pl.normal;
      if (no_slip_)
        u = 2 * uw - u;
      else
        u -= (2 * (u - uw).dot(pl.normal)) * pl.normal;
      if (hydrostatic_)
        p -= 2 * d * rho * (g_ - motion_.acceleration_at(pl.group, foot)).dot(pl.normal);
    }
    return true;
  }

  // Collects the ghosts within the support of fluid particle i into the scratch and
  // evaluates the kernel for them in one batch.
  void collect(std::size_t i, const StepContext<D>& c, Scratch& s) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    s.r.clear(), s.x_ig.clear(), s.u_ig.clear(), s.mass.clear(), s.pressure.clear(),
        s.density.clear(), s.op.clear();
    int masks[8], single[8];
    const int n = reflections(x[i], masks);
    for (int o = 0; o < n; ++o)
      single[o] = std::popcount(static_cast<unsigned>(masks[o])) == 1
                      ? std::countr_zero(static_cast<unsigned>(masks[o]))
                      : -1;
    const double r2max = support_ * support_;
    for (int o = 0; o < n; ++o) {
      Vec<D> image = x[i], dummy_u = u[i];
      double dummy_p = 0;
      reflect(masks[o], image, dummy_u, dummy_p, 0);
      c.cells.for_each_candidate(image, [&](std::uint32_t j) {
        if (kind[j] != kFluid || (x[j] - image).squaredNorm() >= r2max) return;
        Vec<D> xg = x[j], ug = u[j];
        double pg = p[j];
        if (!reflect(masks[o], xg, ug, pg, rho[j])) return;
        // A single reflection only of particles over the wall's faces: past the end of a
        // face (a convex corner, as of a body in the fluid) the plane's image would lie in
        // the fluid, next to real particles.
        if (single[o] >= 0) {
          const Plane& pl = planes_[single[o]];
          const double d = distance(pl, x[j]);
          if (!foot_inside(pl, x[j], d, 1e-9 * dp_)) return;
        }
        const Vec<D> xig = x[i] - xg;
        s.r.push_back(xig.norm());
        s.x_ig.push_back(xig);
        s.u_ig.push_back(u[i] - ug);
        s.mass.push_back(m[j]);
        s.pressure.push_back(pg);
        s.density.push_back(rho[j]);
        s.op.push_back(masks[o]);
      });
    }
    s.w.resize(s.r.size());
    s.f.resize(s.r.size());
    if (!s.r.empty()) c.kernel.evaluate(s.r, h_, s.w, s.f);
  }

  // Acceleration of i from ghost k of the scratch: pressure (seed eq. 32) and
  // artificial viscosity (eq. 33, rho_bar = (rho_i + rho_g)/2, c = c0).
  Vec<D> acceleration(double pi, double rhoi, const Scratch& s, std::size_t k) const {
    // A wall does not pull: a negative pressure bracket (tensile pressures of a thin,
    // splashing layer) is set to zero, else such particles are drawn through the wall.
    double bracket =
        std::max(pi / (rhoi * rhoi) + s.pressure[k] / (s.density[k] * s.density[k]), 0.0);
    const double ux = s.u_ig[k].dot(s.x_ig[k]);
    if (alpha_ > 0 && ux < 0) {
      const double mu = h_ * ux / (s.x_ig[k].squaredNorm() + 0.01 * h_ * h_);
      bracket += (-alpha_ * c0_ * mu + beta_ * mu * mu) / (0.5 * (rhoi + s.density[k]));
    }
    return -(s.mass[k] * bracket * s.f[k]) * s.x_ig[k];
  }

  void run(StepContext<D>& c) {
    refresh_planes(c);
    const auto kind = c[kind_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto a = c[a_];
    const auto drho = c[drho_];
    const auto m = c[m_];
    reactions_.begin(c.size());
    for_each_particle(c.size(), [&](std::size_t i) {
      if (kind[i] != kFluid) return;
      static thread_local Scratch s;
      collect(i, c, s);
      Vec<D> acc = Vec<D>::Zero();
      double rate = 0;
      for (std::size_t k = 0; k < s.r.size(); ++k) {
        const Vec<D> ak = acceleration(p[i], rho[i], s, k);
        acc += ak;
        rate += s.mass[k] * s.f[k] * s.u_ig[k].dot(s.x_ig[k]);  // seed eq. 31
        if (reactions_.active()) add_reaction(i, s.op[k], -m[i] * ak);
      }
      a[i] += acc;
      drho[i] += rate;
    });
    reactions_.finish(c[x_]);
  }

  // The reaction -m_i a_ik of ghost k on the rigid bodies among its walls, split evenly
  // between the walls of its reflection (a corner ghost), as in the force probe.
  void add_reaction(std::size_t i, int mask, const Vec<D>& f) {
    const int walls = std::popcount(static_cast<unsigned>(mask));
    for (std::size_t q = 0; q < planes_.size(); ++q) {
      if (!((mask >> q) & 1)) continue;
      const int slot = reactions_.slot(planes_[q].group);
      if (slot >= 0) reactions_.add(i, slot, f / walls);
    }
  }

  void reflect_crossings(StepContext<D>& c) {
    const auto x = c[x_out_];
    const auto u = c[u_out_];
    const auto kind = c[kind_];
    const long before = reflected_;
    refresh_planes(c);
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      hits_.clear();
      for (std::uint32_t k = 0; k < planes_.size(); ++k) {
        const double d = distance(planes_[k], x[i]);
        if (std::abs(d) < support_ && foot_inside(planes_[k], x[i], d, 1e-9 * dp_))
          hits_.push_back({d, planes_[k].group, k});
      }
      const std::size_t crossed = boundaries::crossed_faces(hits_);
      for (std::size_t h = 0; h < crossed; ++h) {
        const Plane& pl = planes_[hits_[h].face];
        const double d = distance(pl, x[i]);  // a first reflection may have cleared it
        if (d >= 0) continue;
        boundaries::reflect_into_fluid(x[i], u[i], pl.normal, d, motion_, pl.group);
        ++reflected_;
      }
    }
    boundaries::write_crossing_count(c, crossings_probe_, before, reflected_);
  }

  // Force of the fluid on each wall object: minus the ghost accelerations times the
  // fluid masses; a corner ghost's share is split between its walls.
  void write_forces(StepContext<D>& c) {
    if (!clock_.due(c.time)) return;
    refresh_planes(c);
    const auto kind = c[kind_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto x = c[x_];
    boundaries::ObjectLoads<D> loads(motion_.centres());
    Scratch s;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      collect(i, c, s);
      for (std::size_t k = 0; k < s.r.size(); ++k) {
        const Vec<D> f = -m[i] * acceleration(p[i], rho[i], s, k);
        const int walls = std::popcount(static_cast<unsigned>(s.op[k]));
        // Applied at the foot of i on each wall of the reflection (torque).
        for (std::size_t q = 0; q < planes_.size(); ++q) {
          if (!((s.op[k] >> q) & 1)) continue;
          const Plane& pl = planes_[q];
          const Vec<D> foot = x[i] - distance(pl, x[i]) * pl.normal;
          loads.add(pl.group, f / walls, foot);
        }
      }
    }
    c.write_probe(probe_, loads.row(force_groups_));
  }

  bool no_slip_, hydrostatic_;
  double alpha_, beta_, force_interval_;
  double h_ = 0, dp_ = 0, support_ = 0, c0_ = 0;
  SampleClock clock_{force_interval_};
  Vec<D> g_ = Vec<D>::Zero();
  std::vector<Plane> planes_;
  std::vector<std::string> names_;
  std::vector<std::uint32_t> force_groups_;
  boundaries::WallObjectMotion<D> motion_;
  boundaries::BodyReactions<D> reactions_;
  int probe_ = -1, crossings_probe_ = -1;
  long reflected_ = 0;
  std::vector<boundaries::FaceHit> hits_;  // reflect_crossings' scratch (serial)
  Reading<VectorField> x_, u_;
  Reading<ScalarField> p_, rho_, m_;
  Reading<KindColumn> kind_;
  Writing<VectorField> x_out_, u_out_, a_;
  Writing<ScalarField> drho_;
};

}  // namespace

namespace boundaries {

void register_ghost(Registry& registry) {
  registry.add_component<GhostBoundaryLibersky1993>(
      {"boundary.ghost",
       "boundary",
       "mirror (ghost) particles at planar walls and box corners; walls excluded from SPH sums",
       "Libersky et al. (1993) J. Comput. Phys. 109:67; seed slide 44; "
       "docs/physics/boundaries.md 5b",
       "ghost g of fluid particle j at a wall (normal n, distance d_j):\n"
       "x_g = x_j - 2 d_j n,  rho_g = rho_j,  m_g = m_j,  p_g = p_j - 2 d_j rho_j (g - a_w) . n\n"
       "free slip: u_g = u_j - 2 [(u_j - u_w) . n] n;  no slip: u_g = 2 u_w - u_j",
       {wall_viscosity("free_slip",
                       "ghost velocity: mirrored normal component (free_slip) or 2 u_w - u "
                       "(no_slip)"),
        boolean("hydrostatic_pressure", true,
                "ghost pressure p - 2 d rho (g - a_w).n; false: p_g = p"),
        number("alpha", 0, "-",
               "artificial viscosity alpha with ghosts (eq. 33); use the "
               "value of viscosity.artificial",
               0, 10),
        number("beta", 0, "-", "artificial viscosity beta with ghosts", 0, 10),
        number("force_interval", 0, "s",
               "write probes/ghost_wall_forces.csv (force, and torque about the centroid, on "
               "each wall object) at this interval; 0: off",
               0, 1e9)},
       {{"velocity", "", "renamed to \"viscosity\" (values free_slip, no_slip as before)"}}});
}

}  // namespace boundaries
}  // namespace flumen
