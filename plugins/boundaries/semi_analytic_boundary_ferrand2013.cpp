// Semi-analytic walls (Ferrand et al. 2013; seed section 3.4, Di Monaco et al. 2011).
// Longer than the project's ~400 lines on purpose: one component whose stages (gamma and
// its gradient, the wall terms, the reflection guard, the force probe) share the per-
// particle lists of face pairs found in the first; the closed-form integrals live in
// semi_analytic_wendland{2d,3d}.cpp, the shared surface setup in wall_objects.hpp.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>

#include "boundaries.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"
#include "semi_analytic_wendland2d.hpp"
#include "semi_analytic_wendland3d.hpp"
#include "wall_objects.hpp"

namespace flumen {
namespace {

// The wall is the set of surface elements s of the wall objects (segments in 2D,
// polygons in 3D, normal n_s into the fluid). The kernel support of fluid particle a is
// cut by the wall; with Gamma_as the kernel mass behind s and G_as = int_s W dS (closed
// forms of docs/physics/boundaries.md 5d.1, Wendland C2 only), gamma_a = 1 - sum_s Gamma_as and
// grad gamma_as = G_as n_s. Unified semi-analytic walls of Ferrand et al. (2013), IJNMF
// 71:446 (docs/physics/boundaries.md 5d.2), with the particle sums of fluid.continuity and
// fluid.momentum
// (the wall particles, markers of the objects, are declared out of those sums and of the
// viscosity):
//   Du_a/Dt = g + (1/gamma_a) [ (particle sums) + (wall pressure term) + (wall viscosity) ]
//   Drho_a/Dt = (1/gamma_a) [ (particle sums) - rho_a sum_s (u_a - u_s) . n_s G_as ]
// gamma is evolved along the particle paths between successive rate evaluations
// (GPUSPH integrate_gamma),
//   gamma^{k+1} = gamma^k + 1/2 (grad gamma^k + grad gamma^{k+1}) . (x^{k+1} - x^k)
//                 - 1/2 (sum_s G_as n_s . u_s |^k + ... |^{k+1}) (t^{k+1} - t^k),
// from the closed form at t = 0; the closed form is recomputed every `check_interval`
// steps, the largest drift written to probes/semi_analytic_gamma.csv, and a gamma that has
// drifted by more than `gamma_reset` takes the closed form (the path integral fails for a
// particle thrown across the support in a step; left alone, its wrong 1/gamma stays with it:
// the SPHERIC tank at H/30 kept a gamma of 0.515 at the edge of the support for 2 s, and
// blew up there).
//
// The elements s are the wall faces as given (box faces, polyline segments, mesh
// triangles), not cut: the wall pressure seen by particle a is its Neumann extension
//   p_sa(x') = max(p_a + rho_a (g - a_s).(x' - x_a), 0)
// (zero pressure above the level where it vanishes, e.g. a dry wall above the free
// surface), integrated exactly over each face with the first moment of W (the face is
// clipped at the zero-pressure line; docs/physics/boundaries.md 5d.1 edge integrals).
// Wall pressure term. Ferrand's form ("ferrand") is
//   sum_s rho_s (p_a/rho_a^2 + p_s/rho_s^2) G_as n_s  (here with rho_s = rho_a, p_s = p_sa).
// Its uniform part p_a cancels against the particle sum -(p_a/rho_a^2) sum_b m_b grad W_ab
// only in the continuum: on a lattice with h = 2 dp, sum_b V_b grad W_ab differs from
// grad gamma_a by 2-20 % in the first rows, an error of 20-65 % of g at the bottom of a
// 25 dp deep tank (measured; docs/validation/boundaries.md). The default ("consistent")
// makes the balance along the wall normals exact for a uniform and a hydrostatic pressure:
//   2 (p_a/rho_a^2) P sum_b m_b grad W_ab + sum_s n_s int_s [(p_sa - p_a)/rho_a] W dS,
// with P the projector on the span of the wall normals (eigenvectors of
// M = sum_s G_as n_s n_s^T with eigenvalues above 1e-3 of the largest). Along P the
// particle sum then becomes the difference form -sum_b V_b (p_b - p_a) grad W_ab, whose
// lattice error scales with h grad p instead of p; across P (the free surface) the
// standard form is kept. Both equal Ferrand's term in the continuum.
//
// Wall viscosity: artificial viscosity for the approaching normal velocity, by the
// correspondence sum_b m_b X grad W_ab -> -sum_s rho_s X grad gamma_as,
//   + sum_s rho_s Pi_as G_as n_s, Pi_as of eq. 33 with x_as = delta_as n_s,
// and with `no_slip` the Morris-type term of 5d.2, -sum_s 2 nu (u_a - u_s)/delta_as G_as,
// nu = alpha h c0 / (2 (d + 2)). Without them the still tank is not damped near the walls
// and particles drift through the side walls within 2 s (measured).
template <int D>
class SemiAnalyticBoundaryFerrand2013 final : public Component<D> {
 public:
  explicit SemiAnalyticBoundaryFerrand2013(const Parameters& p)
      : analytic_(p.string("gamma") == "analytic"),
        consistent_(p.string("form") == "consistent"),
        check_interval_(p.integer("check_interval")),
        min_gamma_(p.number("min_gamma")),
        gamma_reset_(p.number("gamma_reset")),
        force_interval_(p.number("force_interval")),
        alpha_(p.number("alpha")),
        no_slip_(p.string("viscosity") == "no_slip") {}

  void setup(SetupContext<D>& s) override {
    const auto& c = s.constants();
    h_ = c.smoothing_length;
    dp_ = c.spacing;
    support_ = c.support_radius;
    g_ = c.template gravity_vector<D>();
    check_wendland(s.kernel());
    c0_ = s.eos().reference_sound_speed();
    nu_ = alpha_ * h_ * c0_ / (2 * (D + 2));
    // The marker particles take no part in the fluid's sums: the faces are the wall.
    auto index =
        boundaries::setup_surface_walls(s, "boundary.semi_analytic", "integrates over walls");
    grids_.resize(index.objects());
    names_ = std::move(index.names);
    faces_ = std::move(index.faces);
    group_ = std::move(index.group);
    build_grids();
    motion_.initialise(s);
    current_ = faces_;

    auto& P = s.particles();
    gamma_ = P.add_scalar("gamma", s.component_name(), 1.0);
    grad_gamma_ = P.add_vector("grad_gamma", s.component_name());
    gamma_x_ = P.add_vector("gamma_position", s.component_name());
    gamma_flux_ = P.add_scalar("gamma_wall_flux", s.component_name());
    {
      auto st = s.add_stage({.name = "semi_analytic_walls", .phase = Phase::state});
      x_ = st.reads(field::position);
      u_ = st.reads(field::velocity);
      p_ = st.reads(field::pressure, kFluid);
      rho_ = st.reads(field::density, kFluid);
      kind_ = st.reads(field::kind);
      gamma_out_ = st.updates(gamma_);
      grad_out_ = st.updates(grad_gamma_);
      xprev_out_ = st.updates(gamma_x_);
      flux_out_ = st.updates(gamma_flux_);
      motion_.declare_reads(st);  // the hydrostatic wall pressure uses a_wall
      st.run([this](StepContext<D>& c) { walls(c); });
    }
    {
      auto st = s.add_stage({.name = "semi_analytic_wall_terms", .phase = Phase::rates});
      x_ = st.reads(field::position);
      u_ = st.reads(field::velocity);
      p_ = st.reads(field::pressure);
      rho_ = st.reads(field::density);
      m_ = st.reads(field::mass);
      kind_ = st.reads(field::kind);
      grad_in_ = st.reads(grad_gamma_);
      acc_ = st.accumulates(field::acceleration, kFluid);
      drho_ = st.accumulates(field::density_rate);
      reactions_.initialise(s, st);  // the load of the rigid bodies
      for (const auto& surface : s.wall_surfaces())
        for (const std::uint32_t g : reactions_.objects())
          if (surface.group == g)
            for (const auto& e : surface.elements)
              body_elements_.push_back({e, e, g, element_area(e), 0.0});
      st.run([this](StepContext<D>& c) { wall_terms(c); });
    }
    {
      auto st = s.add_stage({.name = "semi_analytic_renormalisation", .phase = Phase::coupling});
      gamma_in_ = st.reads(gamma_);
      kind_ = st.reads(field::kind);
      acc_ = st.updates(field::acceleration, kFluid);
      drho_ = st.updates(field::density_rate);
      st.run([this](StepContext<D>& c) { renormalise(c); });
    }
    // A particle that crosses a face anyway (a fast, thin layer) is reflected back and
    // counted: behind the wall it would see no wall at all.
    crossings_probe_ = s.add_probe_output("semi_analytic_wall_crossings", {"reflected_total"});
    {
      auto st = s.add_stage({.name = "semi_analytic_wall_reflection", .phase = Phase::post_step});
      x_out_ = st.updates(field::position);
      u_out_ = st.updates(field::velocity);
      kind_ = st.reads(field::kind);
      // A reflected particle's gamma restarts from the closed form at its new place.
      gamma_out_ = st.updates(gamma_);
      grad_out_ = st.updates(grad_gamma_);
      xprev_out_ = st.updates(gamma_x_);
      flux_out_ = st.updates(gamma_flux_);
      st.run([this](StepContext<D>& c) { reflect_crossings(c); });
    }
    gamma_probe_ =
        s.add_probe_output("semi_analytic_gamma", {"max_drift", "min_gamma", "reset_total"});
    {
      auto st = s.add_stage({.name = "semi_analytic_gamma_check", .phase = Phase::observe});
      st.reads(gamma_);
      st.reads(field::kind);
      st.run([this](StepContext<D>& c) {
        if (!check_due_) return;
        const double v[3] = {last_drift_, last_min_gamma_, double(resets_)};
        c.write_probe(gamma_probe_, v);
        check_due_ = false;
      });
    }
    if (force_interval_ > 0) {
      const auto columns = boundaries::force_columns(s.wall_surfaces(), force_groups_);
      force_probe_ = s.add_probe_output("semi_analytic_wall_forces", columns);
      auto st = s.add_stage({.name = "semi_analytic_wall_forces", .phase = Phase::observe});
      x_ = st.reads(field::position);
      p_ = st.reads(field::pressure);
      rho_ = st.reads(field::density);
      m_ = st.reads(field::mass);
      kind_ = st.reads(field::kind);
      st.reads(gamma_);
      st.run([this](StepContext<D>& c) { write_forces(c); });
    }
  }

  void save_state(ComponentState& state) const override {
    clock_.save(state, "next_force_sample");
    state.put("previous_time", previous_time_);
    state.put("initialised", initialised_);
    state.put("check_due", check_due_);
    state.put("checked_step", checked_step_);
    state.put("last_drift", last_drift_);
    state.put("last_min_gamma", last_min_gamma_);
    state.put("reflected", reflected_);
    state.put("gamma_resets", resets_);
  }
  void restore_state(const ComponentState& state) override {
    clock_.restore(state, "next_force_sample");
    previous_time_ = state.number("previous_time");
    initialised_ = state.number("initialised") != 0;
    check_due_ = state.number("check_due") != 0;
    checked_step_ = state.integer("checked_step");
    last_drift_ = state.number("last_drift");
    last_min_gamma_ = state.number("last_min_gamma");
    reflected_ = state.integer("reflected");
    resets_ = state.integer("gamma_resets");
  }

 private:
  // The closed forms are those of the Wendland C2 kernel: check the kernel's shape.
  // The largest relative mismatch between the lattice's v.sum_b V_b grad W_ab and the
  // analytic v.grad gamma that the consistent form takes for the lattice (2-20 % in the
  // first rows of a filled support); beyond it a free surface is inside the support, and the
  // analytic value is kept.
  static constexpr double kLatticeMismatch = 0.25;
  static void check_wendland(const Kernel& k) {
    const double sigma = D == 2 ? 7.0 / (4.0 * std::numbers::pi) : 21.0 / (16.0 * std::numbers::pi);
    const double shape[3] = {1.0, 0.1875, 0.0};  // w(0), w(1), w(2) of (1 - q/2)^4 (1 + 2q)
    bool ok = k.support_factor() == 2;
    for (int q = 0; q < 3 && ok; ++q) ok = std::abs(k.value(q, 1.0) - sigma * shape[q]) < 1e-9;
    if (!ok)
      throw InputError(
          "boundary.semi_analytic uses the closed forms of the Wendland C2 kernel: set /kernel "
          "to kernel.wendland_c2");
  }

  // An element of a rigid body's surface: at t = 0, now, its object, area, wall pressure.
  struct BodyElement {
    WallElement<D> reference, now;
    std::uint32_t group;
    double area, pressure;
  };
  static double element_area(const WallElement<D>& e) {
    if constexpr (D == 2) {
      return (e.vertex[1] - e.vertex[0]).norm();
    } else {
      Vec<3> twice = Vec<3>::Zero();
      for (int k = 0; k < e.vertex_count; ++k)
        twice += e.vertex[k].cross(e.vertex[(k + 1) % e.vertex_count]);
      return 0.5 * std::abs(twice.dot(e.normal));
    }
  }

  // Faces binned per object on a grid of cell = support, each face in every cell its
  // bounding box widened by the support overlaps; queried in the object's frame.
  struct FaceGrid {
    Vec<D> lo = Vec<D>::Zero();
    std::array<int, 3> n{1, 1, 1};
    std::vector<std::uint32_t> start, faces;
  };
  void build_grids() {
    const double cell = support_;
    for (std::uint32_t g = 0; g < grids_.size(); ++g) {
      FaceGrid& grid = grids_[g];
      Vec<D> lo = Vec<D>::Constant(INFINITY), hi = Vec<D>::Constant(-INFINITY);
      for (std::size_t f = 0; f < faces_.size(); ++f)
        if (group_[f] == g)
          for (int k = 0; k < faces_[f].vertex_count; ++k)
            lo = lo.cwiseMin(faces_[f].vertex[k]), hi = hi.cwiseMax(faces_[f].vertex[k]);
      if (!(lo[0] <= hi[0])) continue;
      grid.lo = lo - Vec<D>::Constant(cell);
      for (int k = 0; k < D; ++k) grid.n[k] = int(std::ceil((hi[k] - lo[k]) / cell)) + 2;
      const std::size_t cells = std::size_t(grid.n[0]) * grid.n[1] * grid.n[2];
      std::vector<std::vector<std::uint32_t>> lists(cells);
      for (std::size_t f = 0; f < faces_.size(); ++f) {
        if (group_[f] != g) continue;
        Vec<D> flo = faces_[f].vertex[0], fhi = flo;
        for (int k = 1; k < faces_[f].vertex_count; ++k)
          flo = flo.cwiseMin(faces_[f].vertex[k]), fhi = fhi.cwiseMax(faces_[f].vertex[k]);
        std::array<int, 3> c0{0, 0, 0}, c1{0, 0, 0};
        for (int k = 0; k < D; ++k) {
          c0[k] = std::max(0, int(std::floor((flo[k] - cell - grid.lo[k]) / cell)));
          c1[k] = std::min(grid.n[k] - 1, int(std::floor((fhi[k] + cell - grid.lo[k]) / cell)));
        }
        for (int z = c0[2]; z <= c1[2]; ++z)
          for (int y = c0[1]; y <= c1[1]; ++y)
            for (int x = c0[0]; x <= c1[0]; ++x)
              lists[x + std::size_t(grid.n[0]) * (y + std::size_t(grid.n[1]) * z)].push_back(
                  std::uint32_t(f));
      }
      grid.start.assign(cells + 1, 0);
      for (std::size_t k = 0; k < cells; ++k) grid.start[k + 1] = grid.start[k] + lists[k].size();
      for (const auto& l : lists) grid.faces.insert(grid.faces.end(), l.begin(), l.end());
    }
  }
  template <class F>
  void for_each_face(const Vec<D>& x, F&& f) const {
    for (std::uint32_t g = 0; g < grids_.size(); ++g) {
      const FaceGrid& grid = grids_[g];
      if (grid.start.empty()) continue;
      const Vec<D> y = motion_.to_reference(g, x) - grid.lo;
      std::size_t cell = 0, stride = 1;
      bool inside = true;
      for (int k = 0; k < D; ++k) {
        const int c = int(std::floor(y[k] / support_));
        inside = inside && c >= 0 && c < grid.n[k];
        cell += stride * std::size_t(c);
        stride *= grid.n[k];
      }
      if (!inside) continue;
      for (std::uint32_t k = grid.start[cell]; k < grid.start[cell + 1]; ++k) f(grid.faces[k]);
    }
  }

  // One particle-face pair: G_as, the part G+ of it where the Neumann wall pressure is
  // positive, hydro = int_{s+} (g - a_s).(x' - x_a) W dS, and Gamma_as when asked.
  struct Pair {
    std::uint32_t face;
    double surface, positive, hydro, volume, delta;
  };
  bool integrals(std::size_t f, const Vec<D>& x, double p_over_rho, bool volume, Pair& out) const {
    // `out` is written only for a pair: find_pairs fills slot after slot, and the slot
    // after a particle's last pair is the next particle's, filled by another thread.
    Pair pair{};
    if (!element_integrals(current_[f], group_[f], x, p_over_rho, volume, pair)) return false;
    pair.face = std::uint32_t(f);
    out = pair;
    return true;
  }
  // The same for element e of object `group` (all but out.face; `out` is scratch).
  bool element_integrals(const WallElement<D>& e, std::uint32_t group, const Vec<D>& x,
                         double p_over_rho, bool volume, Pair& out) const {
    const double delta = (x - e.vertex[0]).dot(e.normal);
    if (delta <= 0 || delta >= support_) return false;
    // The wall acceleration at the foot of x (uniform over the face for a translation).
    const Vec<D> gs = g_ - motion_.acceleration_at(group, x - delta * e.normal);
    out.delta = delta;
    // Zero-pressure level: p_a + rho_a gs.(x' - x_a) >= 0  <=>  gs.x' >= gs.x_a - p_a/rho_a.
    const double bound = gs.dot(x) - p_over_rho;
    if constexpr (D == 2) {
      const Vec<2> a = e.vertex[0], b = e.vertex[1];
      const Vec<2> t = (b - a).normalized();
      const double t0 = (a - x).dot(t), t1 = (b - x).dot(t);
      out.surface = semi_analytic::segment_surface_integral(delta, t0, t1, h_);
      out.volume = volume ? semi_analytic::segment_volume_integral(delta, t0, t1, h_) : 0.0;
      if (out.surface == 0 && out.volume == 0) return false;
      // Clip [t0, t1] to gs.(x + tau t - delta n) >= bound (gs.x' is linear in tau).
      const double base = gs.dot(x - delta * e.normal) - bound, slope = gs.dot(t);
      double c0 = t0, c1 = t1;
      if (std::abs(slope) < 1e-300) {
        if (base < 0) c1 = c0;
      } else if (slope > 0) {
        c0 = std::max(c0, -base / slope);
      } else {
        c1 = std::min(c1, -base / slope);
      }
      if (c1 > c0) {
        out.positive = c0 == t0 && c1 == t1
                           ? out.surface
                           : semi_analytic::segment_surface_integral(delta, c0, c1, h_);
        const double moment = semi_analytic::segment_first_moment(delta, c0, c1, h_);
        out.hydro = slope * moment - delta * gs.dot(e.normal) * out.positive;
      } else {
        out.positive = out.hydro = 0;
      }
    } else {
      Eigen::Vector3d v[8], clipped[8];
      for (int k = 0; k < e.vertex_count; ++k) v[k] = e.vertex[k];
      const auto whole =
          semi_analytic::polygon_integrals(v, e.vertex_count, e.normal, x, h_, volume);
      out.surface = whole.surface;
      out.volume = whole.volume;
      if (out.surface == 0 && out.volume == 0) return false;
      const int m = semi_analytic::clip_polygon(v, e.vertex_count, gs, bound, clipped);
      if (m > 0) {
        const auto part =
            semi_analytic::polygon_integrals(clipped, m, e.normal, x, h_, false, true);
        out.positive = part.surface;
        // The moment is dimensionless (h^0): int (x' - foot) W dS.
        out.hydro = gs.dot(part.moment) - delta * gs.dot(e.normal) * part.surface;
      } else {
        out.positive = out.hydro = 0;
      }
    }
    return true;
  }

  // Pairs (fluid particle, face) by fluid particle: count, then fill.
  void find_pairs(const StepContext<D>& c, bool volume) {
    const auto x = c[x_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const std::size_t n = c.size();
    offset_.resize(n + 1);
    for_each_particle(n, [&](std::size_t a) {
      std::uint32_t count = 0;
      if (kind[a] == kFluid) {
        Pair pair{};
        for_each_face(x[a], [&](std::uint32_t f) {
          count += integrals(f, x[a], p[a] / rho[a], volume, pair);
        });
      }
      offset_[a + 1] = count;
    });
    offset_[0] = 0;
    for (std::size_t a = 0; a < n; ++a) offset_[a + 1] += offset_[a];
    if (pairs_.size() < offset_[n]) pairs_.resize(offset_[n] + offset_[n] / 4);
    for_each_particle(n, [&](std::size_t a) {
      if (kind[a] != kFluid) return;
      std::size_t k = offset_[a];
      for_each_face(x[a], [&](std::uint32_t f) {
        k += integrals(f, x[a], p[a] / rho[a], volume, pairs_[k]);
      });
    });
  }

  // Places the faces with their objects' rigid motion (vertices x = c + R (X - c0)).
  void refresh_faces() {
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::uint32_t g = group_[f];
      current_[f] = motion_.moving(g) ? motion_.place(g, faces_[f]) : faces_[f];
    }
  }

  // The velocity of face f at the foot of a pair (the face's velocity varies along it
  // when the object rotates; the value at the foot is used for the whole face).
  Vec<D> wall_velocity(const Pair& q, const Vec<D>& x) const {
    const auto& e = current_[q.face];
    return motion_.velocity_at(group_[q.face], x - q.delta * e.normal);
  }

  void walls(StepContext<D>& c) {
    motion_.update(c);
    refresh_faces();
    const bool check =
        !initialised_ || analytic_ ||
        (check_interval_ > 0 && c.step % check_interval_ == 0 && c.step != checked_step_);
    find_pairs(c, check);
    // gamma: closed form at t = 0 (or always, "analytic"); else evolved along the path.
    const auto x = c[x_];
    const auto kind = c[kind_];
    const auto gamma = c[gamma_out_];
    const auto grad = c[grad_out_];
    const auto xprev = c[xprev_out_];
    const auto flux = c[flux_out_];
    const double dt = c.time - previous_time_;
    const bool evolve = initialised_ && !analytic_;
    std::atomic<long> resets{0};
    const double drift = reduce_max(c.size(), 0.0, [&](std::size_t a) {
      if (kind[a] != kFluid) return 0.0;
      Vec<D> gr = Vec<D>::Zero();
      double fl = 0, closed = 1;
      for (std::size_t k = offset_[a]; k < offset_[a + 1]; ++k) {
        const Pair& q = pairs_[k];
        gr += q.surface * current_[q.face].normal;
        fl += q.surface * current_[q.face].normal.dot(wall_velocity(q, x[a]));
        closed -= q.volume;
      }
      double d = 0;
      if (evolve) {
        gamma[a] += 0.5 * (grad[a] + gr).dot(x[a] - xprev[a]) - 0.5 * (flux[a] + fl) * dt;
        // (A particle behind a face is reflected after the step, and its gamma restarted
        // there: reflect_crossings.)
        if (check && !behind_a_face(x[a])) {
          d = std::abs(gamma[a] - closed);
          if (gamma_reset_ > 0 && d > gamma_reset_) {
            gamma[a] = closed;
            resets.fetch_add(1, std::memory_order_relaxed);
          }
        }
      } else {
        gamma[a] = closed;
      }
      grad[a] = gr;
      flux[a] = fl;
      xprev[a] = x[a];
      return d;
    });
    resets_ += resets.load();
    if (check && evolve) {
      last_drift_ = drift;
      last_min_gamma_ = -reduce_max(c.size(), -INFINITY, [&](std::size_t a) {
        return kind[a] == kFluid ? -gamma[a] : -INFINITY;
      });
      checked_step_ = c.step;
      check_due_ = true;
    }
    initialised_ = true;
    previous_time_ = c.time;
  }

  void wall_terms(StepContext<D>& c) {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto grad_gamma = c[grad_in_];
    const auto acc = c[acc_];
    const auto drho = c[drho_];
    const auto& nl = c.neighbours;
    reactions_.begin(c.size());
    for_each_particle(c.size(), [&](std::size_t a) {
      if (kind[a] != kFluid || offset_[a] == offset_[a + 1]) return;
      Vec<D> sum_a = Vec<D>::Zero();
      Eigen::Matrix<double, D, D> normals = Eigen::Matrix<double, D, D>::Zero();
      double sum_d = 0;
      const double pa = p[a] / rho[a];
      for (std::size_t k = offset_[a]; k < offset_[a + 1]; ++k) {
        const Pair& q = pairs_[k];
        const auto& n = current_[q.face].normal;
        // int_s (p_sa - p_a)/rho_a W dS: hydro on s+, -p_a/rho_a on the rest.
        const double wall = q.hydro - pa * (q.surface - q.positive);
        // Ferrand's uniform part p_a/rho_a G (twice: p_a + p_sa = 2 p_a + (p_sa - p_a)).
        sum_a += (consistent_ ? wall : wall + 2 * pa * q.surface) * n;
        normals += q.surface * n * n.transpose();
        const Vec<D> uas = u[a] - wall_velocity(q, x[a]);
        sum_d -= rho[a] * q.surface * uas.dot(n);
        // Artificial viscosity with the wall (eq. 33, x_as = delta_as n_s): normal motion.
        const double un = uas.dot(n);
        Vec<D> viscous = Vec<D>::Zero();
        if (alpha_ > 0 && un < 0) {
          const double mu = h_ * un * q.delta / (q.delta * q.delta + 0.01 * h_ * h_);
          viscous += (-alpha_ * c0_ * mu * q.surface) * n;
        }
        // No slip: -2 nu (u_a - u_s) / delta_as G_as (docs/physics/boundaries.md 5d.2, delta_as >=
        // dp/2), nu = alpha h c0 / (2 (d + 2)) (Monaghan 2005, Rep. Prog. Phys. 68:1703).
        if (no_slip_) viscous -= (2 * nu_ * q.surface / std::max(q.delta, 0.5 * dp_)) * uas;
        sum_a += viscous;
        // A rigid body's load, viscous part: the reaction of these terms without the
        // 1/gamma_a, on the line through x_a (the pressure part: body_pressure_loads).
        if (const int slot = reactions_.slot(group_[q.face]); slot >= 0)
          reactions_.add(a, slot, -m[a] * viscous);
      }
      if (consistent_) {
        // 2 (p_a/rho_a^2) P sum_b m_b grad W_ab: along the wall normals the particle sum
        // becomes the difference form (see the class comment).
        Vec<D> discrete = Vec<D>::Zero();
        const KernelRow kv(nl, a);
        for (std::size_t k = nl.begin(a); k < nl.end(a); ++k) {
          const std::uint32_t b = nl.j[k];
          if (kind[b] == kFluid) discrete += (m[b] * kv.f(k)) * nl.displacement(x, a, k);
        }
        // Along each wall-normal direction v (eigenvectors of M with eigenvalues above
        // 1e-3 of the largest) the discrete v.sum_b V_b grad W_ab replaces v.grad gamma,
        // where they differ by at most kLatticeMismatch: a larger mismatch means a free
        // surface inside the support, where the standard form must stay. (Clamping the
        // lattice value to [1/2, 3/2] of the analytic one instead made the pressure at a
        // wall under impact swing between -0.4 and +8 rho g H: Buchner's P1, measured.)
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> eig(normals);
        const double top = eig.eigenvalues().maxCoeff();
        const Vec<D>& grad = grad_gamma[a];
        for (int k = 0; k < D; ++k) {
          if (eig.eigenvalues()[k] <= 1e-3 * top) continue;
          // The eigenvector's sign is arbitrary: take it along grad gamma, so that the
          // replacement does not depend on it (it did: the two side walls of a tank differed).
          Vec<D> v = eig.eigenvectors().col(k);
          if (v.dot(grad) < 0) v = -v;
          const double analytic = v.dot(grad), lattice = v.dot(discrete) / rho[a];
          const double used =
              analytic > 0 && std::abs(lattice - analytic) <= kLatticeMismatch * analytic
                  ? lattice
                  : analytic;
          sum_a += (2 * pa * used) * v;
        }
      }
      acc[a] += sum_a;
      drho[a] += sum_d;
    });
    reactions_.finish(x);
    if (reactions_.active()) body_pressure_loads(c);
  }

  // The pressure force on the rigid bodies, F = -sum_e p_e A_e n_e over their elements
  // (about dp; docs/physics/coupling.md 7.1) with the Shepard wall pressure of GPUSPH
  // (docs/physics/boundaries.md 5d.2), each fluid particle's Neumann extension averaged over
  // the element:
  //   p_e = sum_a V_a int_e p_ae W dS / max(sum_a V_a int_e W dS, 0.05 A_e),
  //   p_ae = max(p_a + rho_a (g - a_e).(x' - x_a), 0),
  // applied at the element's centroid. The sums of the wall terms themselves weigh a face
  // by the fluid's kernel mass gamma_w, 1/2 on a flat wall but 3/4 at a body's convex
  // corner: unnormalised they overstate the buoyancy of a floating box by 9 % (measured).
  void body_pressure_loads(const StepContext<D>& c) {
    const auto x = c[x_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    for_each_particle(body_elements_.size(), [&](std::size_t k) {
      BodyElement& b = body_elements_[k];
      b.now = motion_.place(b.group, b.reference);
      double pressure = 0, weight = 0;
      Pair q{};
      c.cells.for_each_candidate(b.now.centroid(), [&](std::uint32_t a) {
        if (kind[a] != kFluid) return;
        if (!element_integrals(b.now, b.group, x[a], p[a] / rho[a], false, q)) return;
        pressure += m[a] * (q.hydro + p[a] / rho[a] * q.positive);
        weight += m[a] / rho[a] * q.surface;
      });
      b.pressure = pressure / std::max(weight, 0.05 * b.area);
    });
    for (const BodyElement& b : body_elements_)
      if (b.pressure > 0)
        reactions_.add_resultant(b.group, Vec<D>(-b.pressure * b.area * b.now.normal),
                                 b.now.centroid());
  }

  // True when the foot of x on face f lies inside the face.
  bool foot_inside(std::size_t f, const Vec<D>& x) const {
    const auto& e = current_[f];
    if constexpr (D == 2) {
      const Vec<2> a = e.vertex[0], b = e.vertex[1];
      const double t = (x - a).dot(b - a) / (b - a).squaredNorm();
      return t >= 0 && t <= 1;
    } else {
      for (int k = 0; k < e.vertex_count; ++k) {
        const Vec<3> a = e.vertex[k], b = e.vertex[(k + 1) % e.vertex_count];
        if ((x - a).dot((b - a).cross(e.normal)) > 0) return false;
      }
      return true;
    }
  }

  // Distance from x to face f's polygon (segment in 2D): to the foot where it lies inside,
  // else to the nearest edge (end point in 2D).
  double distance_to_face(std::size_t f, const Vec<D>& x) const {
    const auto& e = current_[f];
    const double delta = (x - e.vertex[0]).dot(e.normal);
    if (foot_inside(f, x)) return std::abs(delta);
    auto to_segment = [&](const Vec<D>& a, const Vec<D>& b) {
      const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      return (x - (a + t * (b - a))).norm();
    };
    if constexpr (D == 2) {
      return to_segment(e.vertex[0], e.vertex[1]);
    } else {
      double d = INFINITY;
      for (int k = 0; k < e.vertex_count; ++k)
        d = std::min(d, to_segment(e.vertex[k], e.vertex[(k + 1) % e.vertex_count]));
      return d;
    }
  }

  // The faces a particle outside every face's prism is behind (boundaries::
  // behind_nearest_faces), into hits_; their count.
  std::size_t behind_an_edge(const Vec<D>& x) {
    edges_.clear();
    for_each_face(x, [&](std::uint32_t f) {
      const double d = distance_to_face(f, x);
      if (d < h_)
        edges_.push_back({d, (x - current_[f].vertex[0]).dot(current_[f].normal), group_[f], f});
    });
    return boundaries::behind_nearest_faces(edges_, 1e-9 * h_, hits_);
  }

  // True when x is behind a face within h of it, over the face: a crossing that
  // reflect_crossings will send back.
  bool behind_a_face(const Vec<D>& x) const {
    bool behind = false;
    for_each_face(x, [&](std::uint32_t f) {
      const double delta = (x - current_[f].vertex[0]).dot(current_[f].normal);
      behind = behind || (delta < 0 && delta > -h_ && foot_inside(f, x));
    });
    return behind;
  }

  // The closed forms at x: gamma = 1 - sum_s Gamma_as, its gradient sum_s G_as n_s and the
  // wall flux sum_s G_as n_s . u_s, as walls() sums them.
  void closed_form(const Vec<D>& x, double& gamma, Vec<D>& grad, double& flux) const {
    gamma = 1;
    grad = Vec<D>::Zero();
    flux = 0;
    Pair q{};
    for_each_face(x, [&](std::uint32_t f) {
      if (!integrals(f, x, 0.0, true, q)) return;
      const auto& n = current_[f].normal;
      gamma -= q.volume;
      grad += q.surface * n;
      flux += q.surface * n.dot(wall_velocity(q, x));
    });
  }

  void reflect_crossings(StepContext<D>& c) {
    const auto x = c[x_out_];
    const auto u = c[u_out_];
    const auto kind = c[kind_];
    const auto gamma = c[gamma_out_];
    const auto grad = c[grad_out_];
    const auto xprev = c[xprev_out_];
    const auto flux = c[flux_out_];
    const long before = reflected_;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      hits_.clear();
      for_each_face(x[i], [&](std::uint32_t f) {
        const double delta = (x[i] - current_[f].vertex[0]).dot(current_[f].normal);
        if (std::abs(delta) < h_ && foot_inside(f, x[i])) hits_.push_back({delta, group_[f], f});
      });
      std::size_t crossed = boundaries::crossed_faces(hits_);
      if (crossed == 0 && hits_.empty()) crossed = behind_an_edge(x[i]);
      bool reflected = false;
      for (std::size_t k = 0; k < crossed; ++k) {
        const auto& e = current_[hits_[k].face];
        const double delta = (x[i] - e.vertex[0]).dot(e.normal);  // may be cleared already
        if (delta >= 0) continue;
        boundaries::reflect_into_fluid(x[i], u[i], e.normal, delta, motion_, group_[hits_[k].face]);
        ++reflected_;
        reflected = true;
      }
      // The path integral of gamma cannot follow the particle through the face (the
      // closed form jumps from 1 behind it to 1/2 on it): restart it from the closed form.
      if (reflected) {
        closed_form(x[i], gamma[i], grad[i], flux[i]);
        xprev[i] = x[i];
      }
    }
    boundaries::write_crossing_count(c, crossings_probe_, before, reflected_);
  }

  void renormalise(StepContext<D>& c) {
    const auto gamma = c[gamma_in_];
    const auto kind = c[kind_];
    const auto acc = c[acc_];
    const auto drho = c[drho_];
    for_each_particle(c.size(), [&](std::size_t a) {
      if (kind[a] != kFluid) return;
      const double inv = 1.0 / std::max(gamma[a], min_gamma_);
      acc[a] = g_ + (acc[a] - g_) * inv;
      drho[a] *= inv;
    });
  }

  // Force of the fluid on each wall object, F = -sum_a V_a sum_{s in object} n_s
  // int_s (p_a + p_sa) W dS, from the pairs of the last evaluation. Ferrand's expression
  // (5d.2) also divides by gamma_a; in the continuum the sum over a is
  //   int_s dS' [int_fluid (p + p') W dV] = int_s 2 p' gamma_w dS', gamma_w = 1/2 on a flat
  // wall, i.e. the pressure integral int_s p dS, which the 1/gamma_a (1 to 2 near a wall)
  // overestimates by up to 50 % (measured on the piston). Corners within h are
  // underestimated (gamma_w < 1/2 there).
  void write_forces(StepContext<D>& c) {
    if (!clock_.due(c.time)) return;
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto x = c[x_];
    boundaries::ObjectLoads<D> loads(motion_.centres());
    for (std::size_t a = 0; a + 1 < offset_.size() && a < c.size(); ++a) {
      if (kind[a] != kFluid) continue;
      const double pa = p[a] / rho[a], scale = m[a];
      for (std::size_t k = offset_[a]; k < offset_[a + 1]; ++k) {
        const Pair& q = pairs_[k];
        const double wall = q.hydro - pa * (q.surface - q.positive) + 2 * pa * q.surface;
        const Vec<D>& n = current_[q.face].normal;
        // Applied at the foot of a on the face (torque).
        loads.add(group_[q.face], -scale * wall * n, Vec<D>(x[a] - q.delta * n));
      }
    }
    c.write_probe(force_probe_, loads.row(force_groups_));
  }

  bool analytic_, consistent_;
  long check_interval_;
  double min_gamma_, gamma_reset_, force_interval_, alpha_;
  bool no_slip_;
  double h_ = 0, dp_ = 0, support_ = 0, c0_ = 0, nu_ = 0, previous_time_ = 0;
  SampleClock clock_{force_interval_};
  Vec<D> g_ = Vec<D>::Zero();
  std::vector<WallElement<D>> faces_, current_;  // at t = 0, and now
  std::vector<std::uint32_t> group_;
  std::vector<FaceGrid> grids_;
  std::vector<std::string> names_;
  std::vector<std::uint32_t> force_groups_;
  boundaries::WallObjectMotion<D> motion_;
  boundaries::BodyReactions<D> reactions_;
  std::vector<BodyElement> body_elements_;
  std::vector<std::uint32_t> offset_;  // pairs of the last evaluation, by fluid particle
  std::vector<Pair> pairs_;
  ScalarField gamma_, gamma_flux_;
  VectorField grad_gamma_, gamma_x_;
  Reading<VectorField> x_, u_, grad_in_;
  Reading<ScalarField> p_, rho_, m_, gamma_in_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> gamma_out_, flux_out_, drho_;
  Writing<VectorField> grad_out_, xprev_out_, acc_, x_out_, u_out_;
  bool initialised_ = false, check_due_ = false;
  long checked_step_ = -1;
  double last_drift_ = 0, last_min_gamma_ = 1;
  int gamma_probe_ = -1, force_probe_ = -1, crossings_probe_ = -1;
  long reflected_ = 0;
  long resets_ = 0;                        // gammas set to the closed form by gamma_reset, in all
  std::vector<boundaries::FaceHit> hits_;  // reflect_crossings' scratch (serial)
  std::vector<boundaries::EdgeCandidate> edges_;  // behind_an_edge's scratch (serial)
};

}  // namespace

namespace boundaries {

void register_semi_analytic(Registry& registry) {
  registry.add_component<SemiAnalyticBoundaryFerrand2013>(
      {"boundary.semi_analytic",
       "boundary",
       "semi-analytic walls: kernel renormalisation gamma and wall integrals over segments "
       "(2D) and polygons (3D), gamma evolved in time",
       "Ferrand et al. (2013) IJNMF 71:446; seed section 3.4 (Di Monaco et al. 2011); "
       "docs/physics/boundaries.md 5d",
       "gamma_a = 1 - sum_s Gamma_as,  grad gamma_a = sum_s G_as n_s,  G_as = int_s W dS\n"
       "Du_a/Dt = g + (1/gamma_a) [particle sums + wall pressure term + wall viscosity]\n"
       "D rho_a/Dt = (1/gamma_a) [particle sums - rho_a sum_s (u_a - u_s) . n_s G_as]",
       {choice("gamma", "evolved", {"evolved", "analytic"},
               "evolved: integrated along particle paths from the closed form at t = 0; "
               "analytic: closed form at every evaluation"),
        choice("form", "consistent", {"consistent", "ferrand"},
               "wall pressure term: consistent (Neumann wall pressure of each particle, exact "
               "for a uniform and a hydrostatic pressure on the lattice) or ferrand (Ferrand et "
               "al. 2013 with the Shepard wall pressure)"),
        number("alpha", 0.3, "-",
               "artificial viscosity alpha between fluid and wall elements (eq. 33, normal "
               "motion); use the value of viscosity.artificial",
               0, 10),
        wall_viscosity("no_slip",
                       "no_slip: add the wall viscous term with the viscosity of alpha "
                       "(nu = alpha h c0 / (2 (d + 2))); free_slip: not"),
        integer("check_interval", 20,
                "steps between closed-form checks of the evolved gamma (drift written to "
                "probes/semi_analytic_gamma.csv); 0: never",
                0, 1000000000),
        number("min_gamma", 0.1, "-", "lower bound of gamma in the 1/gamma renormalisation", 1e-3,
               1),
        number("gamma_reset", 0.01, "-",
               "at each check, an evolved gamma farther than this from the closed form takes "
               "the closed form (counted in probes/semi_analytic_gamma.csv, reset_total); 0: "
               "never",
               0, 1),
        number("force_interval", 0, "s",
               "write probes/semi_analytic_wall_forces.csv (force, and torque about the "
               "centroid, on each wall object) at this interval; 0: off",
               0, 1e9)},
       {{"no_slip", "",
         "replaced by \"viscosity\": \"no_slip\" (true) or \"free_slip\" (false)"}}});
}

}  // namespace boundaries
}  // namespace flumen
