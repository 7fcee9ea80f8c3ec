// The sediment phase: a saturated mixture with a Mohr-Coulomb yield stress, a
// regularised Bingham-like viscosity, a rigid regime held fixed, and erosion at the bed
// surface by the Shields-van Rijn criterion (docs/physics/sediment.md; Manenti et al. 2012).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "flumen/component.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/no_slip_wall.hpp"
#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"
#include "flumen/sample_clock.hpp"
#include "sediment_model.hpp"

namespace flumen::sediment {
namespace {

// The regime of each particle, as the field sediment.regime holds it.
constexpr double kWater = 0, kMobile = 1, kFixed = 2;

// Per evaluation: (1, state phase) the bed surface of each lattice column, the effective
// pressure, the strain rate (corrected gradient) and the viscosity of every sediment
// particle; (2, rates) the viscous force of every pair with a sediment particle (Morris's
// term with the pair's mean viscosity, or with viscous_form stress_divergence the water's
// viscosity by Morris's term and the plastic part as the divergence of its stress);
// (3, coupling) the regime: a fixed particle is released when it is
// eroded (or yields, with release "yield"), a mobile one in the rigid regime on the bed is
// fixed, and fixed particles get u = a = 0. See docs/physics/sediment.md 8.2-8.5 for each
// rule and its source.
template <int D>
class MohrCoulombSediment final : public Component<D> {
 public:
  using Matrix = Eigen::Matrix<double, D, D>;

  explicit MohrCoulombSediment(const Parameters& p)
      : tan_phi_(std::tan(p.number("friction_angle") * std::numbers::pi / 180)),
        friction_angle_(p.number("friction_angle") * std::numbers::pi / 180),
        cohesion_(p.number("cohesion")),
        d50_(p.number("d50")),
        porosity_(p.number("porosity")),
        mu_max_(p.number("viscosity_limit")),
        mu_water_(p.number("water_viscosity")),
        rest_speed_(p.number("rest_speed")),
        erosion_(p.string("erosion") != "none"),
        pore_pressure_(p.string("pore_pressure") == "hydrostatic"),
        harmonic_(p.string("viscosity_mean") == "harmonic"),
        stress_divergence_(p.string("viscous_form") == "stress_divergence"),
        yield_release_(p.string("release") == "yield"),
        held_rigid_(p.string("rigid_regime") == "held"),
        avalanche_(p.boolean("avalanche")),
        coulomb_bed_(p.string("bed_friction") == "coulomb"),
        overburden_(p.boolean("overburden_floor")),
        slope_correction_(p.boolean("slope_correction")),
        pickup_(p.string("erosion") == "pickup_van_rijn"),
        deposit_anywhere_(p.string("deposit") == "anywhere"),
        fixed_bed_repose_(p.string("repose_surface") == "fixed_bed"),
        probe_name_(p.string("probe")) {
    clock_.interval = p.number("probe_interval");
    if (coulomb_bed_ && !(tan_phi_ > 0))
      throw InputError(
          "\"bed_friction\": \"coulomb\" (the default) needs a friction angle above 0: with "
          "phi = 0 grains on the bed would slide without friction; give \"bed_friction\": "
          "\"viscous\" for a material without friction (a Bingham plastic, no-slip at walls)");
    if (held_rigid_ && !yield_release_)
      throw InputError(
          "\"rigid_regime\": \"held\" acts on particles freed by the slide test: give it "
          "with \"release\": \"yield\" (with release erosion a mobile particle is deposited "
          "on the bed, at any speed)");
  }

  void setup(SetupContext<D>& s) override {
    auto& P = s.particles();
    const auto& k = s.constants();
    rho_w_ = k.density;
    h_ = k.smoothing_length;
    dp_ = k.spacing;
    g_ = std::abs(k.gravity[D - 1]);
    gravity_ = k.template gravity_vector<D>();
    in_sums_ = s.walls().particles_in_sums;
    viscous_walls_ = in_sums_ && s.walls().viscous_wall_particles;
    // Which objects are sediment, and their mixture density.
    const std::size_t objects = s.objects().size();
    std::vector<char> sediment_group(objects, 0);
    bool any = false;
    for (std::uint32_t g = 0; g < objects; ++g)
      if (s.object_phase(g) == "sediment") sediment_group[g] = 1, any = true;
    if (!any)
      throw InputError(
          "no geometry object has \"phase\": \"sediment\"; give the sediment's fluid object "
          "that phase (and its mixture \"density\")");
    if (!P.provided("rest_density"))
      throw InputError(
          "the sediment objects have the water's density; give them the saturated mixture's, "
          "\"density\": rho_s (1 - n) + rho_w n (kg/m^3, e.g. 1750 for sand at n = 0.55)");
    const auto group = P.group();
    const auto r0 = P.scalar(P.find_scalar("rest_density"));
    rho_sat_ = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.kind()[i] == kFluid && sediment_group[group[i]]) {
        if (!(r0[i] > rho_w_))
          throw InputError("sediment object '" + std::to_string(group[i]) + "' has density " +
                           std::to_string(r0[i]) + " kg/m^3, not above the water's " +
                           std::to_string(rho_w_) + ": a saturated mixture is heavier");
        rho_sat_ = std::max(rho_sat_, r0[i]);
        initial_mass_ += P.mass()[i];
      }
    rho_grain_ = (rho_sat_ - porosity_ * rho_w_) / (1 - porosity_);
    // mu_max = 0 asks for the largest limit the acoustic step allows: the viscous step
    // 0.125 h^2 rho_w/mu_max equal to the acoustic h/c0.
    if (!(mu_max_ > 0)) mu_max_ = 0.125 * h_ * rho_w_ * s.eos().reference_sound_speed();
    rest_speed_ = rest_speed_ > 0 ? rest_speed_ : 0.01 * std::sqrt(std::max(g_, 1e-12) * dp_);

    const std::string& owner = s.component_name();
    regime_ = P.add_scalar(s.instance_field("sediment.regime"), owner, kWater);
    viscosity_ = P.add_scalar(s.instance_field("sediment.viscosity"), owner, mu_water_);
    shear_rate_ = P.add_scalar(s.instance_field("sediment.shear_rate"), owner, 0);
    effective_ = P.add_scalar(s.instance_field("sediment.effective_pressure"), owner, 0);
    if (pickup_) scour_ = P.add_scalar(s.instance_field("sediment.scour_depth"), owner, 0);
    {  // every sediment particle starts fixed; the first evaluation releases what yields
      const auto regime = P.scalar(regime_);
      for (std::size_t i = 0; i < P.size(); ++i)
        regime[i] = P.kind()[i] == kFluid && sediment_group[group[i]] ? kFixed : kWater;
    }
    configure_columns(k);
    if (viscous_walls_) {
      // No-slip at particle walls: each wall particle's velocity mirrored through the
      // wall, 2 u_w - (Shepard mean of its fluid neighbours) (Adami et al. 2012, eq. 23),
      // as viscosity.laminar does.
      wall_velocity_ = P.add_vector(s.instance_field("sediment.wall_velocity"), owner);
      auto st = s.add_stage({.name = "sediment_wall_velocity", .phase = Phase::state});
      u_ = st.reads(field::velocity);
      kind_ = st.reads(field::kind);
      uw_out_ = st.writes(wall_velocity_, kWall);
      st.run([this](StepContext<D>& c) { wall_velocity(c); });
    }

    {
      auto st = s.add_stage({.name = "sediment_viscosity", .phase = Phase::state});
      x_ = st.reads(field::position);
      u_ = st.reads(field::velocity);
      p_ = st.reads(field::pressure);
      rho_ = st.reads(field::density);
      m_ = st.reads(field::mass);
      kind_ = st.reads(field::kind);
      regime_in_ = st.reads(regime_);
      mu_out_ = st.writes(viscosity_);
      shear_out_ = st.writes(shear_rate_);
      effective_out_ = st.writes(effective_);
      if (viscous_walls_) uw_ = st.reads(wall_velocity_, kWall);
      st.run([this](StepContext<D>& c) { viscosity(c); });
    }
    {
      auto st = s.add_stage({.name = "sediment_viscous_force", .phase = Phase::rates});
      mu_in_ = st.reads(viscosity_);
      st.reads(regime_);
      if (viscous_walls_) uw_ = st.reads(wall_velocity_, kWall);
      st.reads(field::position), st.reads(field::velocity), st.reads(field::density);
      st.reads(field::mass), st.reads(field::kind);
      a_ = st.accumulates(field::acceleration);
      st.run([this](StepContext<D>& c) { viscous_force(c); });
    }
    {
      auto st = s.add_stage({.name = "sediment_regime", .phase = Phase::coupling});
      regime_out_ = st.updates(regime_);
      a_fix_ = st.updates(field::acceleration);
      u_fix_ = st.updates(field::velocity);
      st.reads(viscosity_), st.reads(field::position), st.reads(field::density);
      st.reads(field::kind);
      if (pickup_) scour_out_ = st.updates(scour_);
      st.run([this](StepContext<D>& c) { regime(c); });
    }
    // The explicit viscous step, dt <= 0.125 h^2 rho/mu over the mobile sediment
    // (Morris et al. 1997, eq. 38); fixed particles are not integrated.
    s.add_time_step_limit("viscous", [this](const ParticleStore<D>& P) {
      const auto mu = P.scalar(viscosity_);
      const auto rho = P.density();
      const auto regime = P.scalar(regime_);
      const double nu = reduce_max(P.size(), 0.0, [&](std::size_t i) {
        return regime[i] == kMobile ? mu[i] / rho[i] : 0.0;
      });
      return nu > 0 ? 0.125 * h_ * h_ / nu : INFINITY;
    });
    if (!probe_name_.empty()) {
      probe_ = s.add_probe_output(
          probe_name_, {"fixed_mass", "mobile_mass", "flushed_mass", "flushed_volume", "eroded"});
      auto st = s.add_stage({.name = "sediment_probe", .phase = Phase::observe});
      st.reads(regime_), st.reads(field::mass), st.reads(field::kind);
      st.run([this](StepContext<D>& c) {
        if (!clock_.due(c.time)) return;
        const auto [fixed, mobile] = masses(c);
        const double flushed = initial_mass_ - fixed - mobile;
        const double row[] = {fixed, mobile, flushed, flushed / rho_sat_, double(eroded_)};
        c.write_probe(probe_, row);
      });
    }
    s.add_summary_figure("eroded_particles", [this] { return double(eroded_); });
    s.add_summary_figure("released_particles", [this] { return double(released_); });
    if (avalanche_)
      s.add_summary_figure("avalanched_particles", [this] { return double(avalanched_); });
    // The final shape of a heap, its front along x_0 and, in 2D, the angle of its face
    // (the slope and column-collapse checks of docs/physics/sediment.md 8.4).
    s.add_summary_figure("front", [this] { return front_; });
    if constexpr (D == 2) {
      s.add_summary_figure("face_angle_deg", [this] { return face_angle(); });
      s.add_summary_figure("repose_error_deg", [this] {
        return std::abs(face_angle() - friction_angle_ * 180 / std::numbers::pi);
      });
    }
  }

  void save_state(ComponentState& state) const override {
    clock_.save(state, "next_sample");
    state.put("eroded", double(eroded_));
    state.put("released", double(released_));
    state.put("avalanched", double(avalanched_));
    state.put("last_regime_time", last_regime_time_);
  }
  void restore_state(const ComponentState& state) override {
    clock_.restore(state, "next_sample");
    eroded_ = state.integer("eroded");
    released_ = state.integer("released");
    avalanched_ = state.integer("avalanched");
    last_regime_time_ = state.number("last_regime_time");
  }

 private:
  // Bins of width dp across the up axis, over the domain box: the bed surface of each.
  void configure_columns(const SceneConstants& k) {
    long columns = 1;
    for (int d = 0; d + 1 < D; ++d) {
      lo_[d] = k.domain_min[d];
      count_[d] = std::max<long>(1, std::lround(std::ceil((k.domain_max[d] - lo_[d]) / dp_)) + 1);
      columns *= count_[d];
    }
    top_.assign(columns, -1);
    fixed_top_.assign(columns, -1);
    floor_.assign(columns, -INFINITY);
    surface_.assign(columns, NAN);
  }
  long column_of(const Vec<D>& x) const {
    long c = 0;
    for (int d = D - 2; d >= 0; --d) {
      const long b = std::clamp<long>(long(std::floor((x[d] - lo_[d]) / dp_)), 0, count_[d] - 1);
      c = c * count_[d] + b;
    }
    return c;
  }
  using Gradient = Eigen::Matrix<double, D - 1, 1>;
  // The gradient grad z_top of the bed surface at column `col`: the least-squares plane
  // (line in 2D) through the tops of the columns within 3 of it. On a lattice the tops
  // step by dp; the fit over 7 columns reads the slope of the staircase, not of a step.
  Gradient bed_gradient(long col, std::span<const Vec<D>> x) const {
    return surface_gradient(top_, col, x);
  }
  // The same fit through `tops`, the chosen particle of each column (-1: none).
  Gradient surface_gradient(const std::vector<long>& tops, long col,
                            std::span<const Vec<D>> x) const {
    constexpr int w = 3;
    constexpr int n = D;  // unknowns: the height and the D - 1 slopes
    Eigen::Matrix<double, n, n> M = Eigen::Matrix<double, n, n>::Zero();
    Eigen::Matrix<double, n, 1> r = Eigen::Matrix<double, n, 1>::Zero();
    const long b0 = col % count_[0], b1 = col / count_[0];
    for (int k1 = (D == 3 ? -w : 0); k1 <= (D == 3 ? w : 0); ++k1)
      for (int k0 = -w; k0 <= w; ++k0) {
        const long c0 = b0 + k0, c1 = b1 + k1;
        if (c0 < 0 || c0 >= count_[0] || c1 < 0 || c1 >= count_[1]) continue;
        const long t = tops[c0 + count_[0] * c1];
        // A column without sediment over a lower wall (the floor beside a heap, whose
        // face would otherwise read as flat) counts as bare: its top where a sediment
        // particle's centre would be one layer below resting on that wall. A higher wall
        // (a side wall) holds the heap and is left out.
        const double floor = floor_[c0 + count_[0] * c1];
        if (t < 0 && !(floor < x[tops[col]][D - 1])) continue;
        const double z = t < 0 ? floor : x[t][D - 1];
        Eigen::Matrix<double, n, 1> phi;
        phi[0] = 1;
        phi[1] = k0 * dp_;
        if constexpr (D == 3) phi[2] = k1 * dp_;
        M += phi * phi.transpose();
        r += phi * z;
      }
    if (M(1, 1) < 8 * dp_ * dp_ || std::abs(M.determinant()) < 1e-12 * std::pow(dp_, 2 * (n - 1)))
      return Gradient::Zero();  // too few columns to fit
    const Eigen::Matrix<double, n, 1> fit = M.ldlt().solve(r);
    return fit.template tail<n - 1>();
  }
  // The slope |grad z_top| of the bed surface at column `col`.
  double bed_slope(long col, std::span<const Vec<D>> x) const {
    return bed_gradient(col, x).norm();
  }
  // With `avalanche`: the bed at column `col` is steeper than the angle of repose, where a
  // column's top is freed and no mobile particle is deposited.
  bool steeper_than_repose(long col, std::span<const Vec<D>> x) const {
    return avalanche_ && bed_slope(col, x) > tan_phi_;
  }
  // With `avalanche`: particle i is the one the avalanche frees, the top of its column on a
  // face steeper than phi; with repose_surface fixed_bed, the highest fixed particle of its
  // column where the fixed bed's surface (under any mobile grains resting on it) is steeper.
  bool avalanches(std::size_t i, std::span<const Vec<D>> x) const {
    const std::vector<long>& tops = fixed_bed_repose_ ? fixed_top_ : top_;
    const long col = column_[i];
    return avalanche_ && tops[col] == long(i) && surface_gradient(tops, col, x).norm() > tan_phi_;
  }
  // theta_c/theta_c0 (docs/physics/sediment.md 8.3) at column `col` under a flow of
  // velocity `flow`: the bed's slopes along and across the flow's horizontal direction.
  double slope_factor(long col, std::span<const Vec<D>> x, const Vec<D>& flow) const {
    Gradient along = flow.template head<D - 1>();
    if (!slope_correction_ || along.norm() == 0) return 1;
    along.normalize();
    const Gradient g = bed_gradient(col, x);
    const double rise = g.dot(along);  // the bed's rise per unit length along the flow
    return slope_shields_factor(-rise, (g - rise * along).norm(), tan_phi_);
  }
  // The angle (deg) of the least-squares line through the column surfaces between 20 and
  // 80 % of the way from the sediment's base to its highest surface: the face of a heap
  // or slope with one face (NaN with fewer than two such columns).
  double face_angle() const {
    double top = -INFINITY;
    for (const double z : surface_)
      if (!std::isnan(z)) top = std::max(top, z);
    double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0;
    for (std::size_t col = 0; col < surface_.size(); ++col) {
      const double z = surface_[col], f = (z - base_) / (top - base_);
      if (std::isnan(z) || f <= 0.2 || f >= 0.8) continue;
      const double xc = lo_[0] + (double(col % count_[0]) + 0.5) * dp_;
      n += 1, sx += xc, sz += z, sxx += xc * xc, sxz += xc * z;
    }
    if (n < 2) return NAN;
    const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);
    return std::atan(std::abs(slope)) * 180 / std::numbers::pi;
  }
  void wall_velocity(StepContext<D>& c) const {
    no_slip_wall_velocity<D>(c.neighbours, c[kind_], c[u_], c[uw_out_]);
  }

  // Stage 1: bed surface per column, pore and effective pressure, strain rate, viscosity.
  void viscosity(StepContext<D>& c) {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto p = c[p_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto regime = c[regime_in_];
    const auto mu = c[mu_out_];
    const auto shear = c[shear_out_];
    const auto effective = c[effective_out_];
    const auto uw = viscous_walls_ ? c[uw_] : std::span<const Vec<D>>();
    const std::size_t n = c.size();
    // The bed surface: the highest sediment particle of each column (one thread, in
    // particle order: the same for any thread count).
    std::fill(top_.begin(), top_.end(), -1);
    std::fill(fixed_top_.begin(), fixed_top_.end(), -1);
    std::fill(floor_.begin(), floor_.end(), -INFINITY);
    front_ = -INFINITY, base_ = INFINITY;
    column_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != kFluid) {
        double& floor = floor_[column_of(x[i])];
        floor = std::max(floor, x[i][D - 1]);
        continue;
      }
      if (regime[i] == kWater) continue;
      const long col = column_of(x[i]);
      column_[i] = col;
      if (top_[col] < 0 || x[i][D - 1] > x[top_[col]][D - 1]) top_[col] = long(i);
      long& fixed_top = fixed_top_[col];
      if (regime[i] == kFixed && (fixed_top < 0 || x[i][D - 1] > x[fixed_top][D - 1]))
        fixed_top = long(i);
      front_ = std::max(front_, x[i][0] + 0.5 * dp_);
      base_ = std::min(base_, x[i][D - 1] - 0.5 * dp_);
    }
    for (std::size_t col = 0; col < top_.size(); ++col)
      surface_[col] = top_[col] < 0 ? NAN : x[top_[col]][D - 1] + 0.5 * dp_;
    if (stress_divergence_) plastic_stress_.resize(n);
    const auto& nl = c.neighbours;
    for_each_particle(n, [&](std::size_t i) {
      if (kind[i] != kFluid || regime[i] == kWater) {
        mu[i] = mu_water_, shear[i] = 0, effective[i] = 0;
        if (stress_divergence_) plastic_stress_[i].setZero();
        return;
      }
      // Pore pressure hydrostatic from the bed surface above (SPHERA doc eq. 4.30): the
      // surface dp/2 above the column's top particle, whose pressure is the water's there
      // plus its own half cell of mixture.
      const long top = top_[column_[i]];
      double pore = 0;
      if (pore_pressure_)
        pore = p[top] - rho[top] * g_ * 0.5 * dp_ +
               rho_w_ * g_ * (x[top][D - 1] + 0.5 * dp_ - x[i][D - 1]);
      effective[i] = std::max(p[i] - pore, 0.0);
      // Within h of the bed surface the SPH pressure falls short of the weight above (the
      // kernel's missing neighbours): p' is at least the buoyant weight of the column's
      // sediment above the particle, (rho_sat - rho_w) g (z_s - z), z_s = z_top + dp/2, so
      // that a grain on the surface keeps its Coulomb friction.
      if (overburden_)
        effective[i] = std::max(effective[i], (rho_sat_ - (pore_pressure_ ? rho_w_ : 0.0)) * g_ *
                                                  (x[top][D - 1] + 0.5 * dp_ - x[i][D - 1]));
      // Velocity gradient with the corrected gradient (Bonet & Lok 1999): B = G A^-1,
      // A = sum_j V_j (x_j - x_i) (x) grad_i W_ij, G = sum_j V_j (u_j - u_i) (x) grad_i W_ij,
      // wall particles at their no-slip velocity (without them the one-sided A is near
      // singular at the wall and the shear rate there came out 30 % lower still); where A
      // is near singular (few neighbours), B = G.
      Matrix A = Matrix::Zero(), G = Matrix::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
        const std::uint32_t j = nl.j[q];
        if (kind[j] != kFluid && !in_sums_) continue;
        const Vec<D> xij = nl.displacement(x, i, q);
        const Vec<D> grad = kv.f(q) * xij;
        const double vj = m[j] / rho[j];
        const Vec<D> uj = kind[j] != kFluid && viscous_walls_ ? uw[j] : u[j];
        A.noalias() -= vj * xij * grad.transpose();
        G.noalias() += vj * (uj - u[i]) * grad.transpose();
      }
      const Matrix B = A.determinant() > 0.25 ? Matrix(G * A.inverse()) : G;
      const Matrix e = 0.5 * (B + B.transpose());
      shear[i] = std::sqrt(2 * e.squaredNorm());  // 2 sqrt(I2), I2 = e:e/2
      const double tau = yield_stress(cohesion_, friction_angle_, effective[i], 0.0);
      mu[i] = mixture_viscosity(tau, shear[i], mu_water_, mu_max_).viscosity;
      // The plastic part of the deviatoric stress over rho^2, 2 (mu - mu_w) (e - tr(e) I/D)
      // / rho^2, for the stress-divergence form of stage 2.
      if (stress_divergence_)
        plastic_stress_[i] = (2 * (mu[i] - mu_water_) / (rho[i] * rho[i])) *
                             (e - (e.trace() / D) * Matrix::Identity());
    });
  }

  // Stage 2, form "morris": Du_i/Dt += sum_j m_j 2 mu_ij F_ij r^2 / (rho_i rho_j (r^2 +
  // 0.01 h^2)) u_ij (Morris, Fox & Zhu 1997, eq. 8, with mu_i + mu_j -> 2 mu_ij, mu_ij the
  // pair's harmonic or arithmetic mean) for each pair with a sediment particle; water pairs
  // are the scene's viscosity's. Form "stress_divergence": the Newtonian part mu_w by the
  // same Morris term (no mean needed), the plastic part as the divergence of its stress,
  // Du_i/Dt += sum_j m_j (S_i + S_j) grad_i W_ij, S = 2 (mu - mu_w) e'/rho^2 (the symmetric
  // SPH divergence of a stress tensor, as for elastic solids: Libersky et al. 1993, J. Comput.
  // Phys. 109:67; S = 0 on water), a wall particle taking the stress of the particle it faces.
  void viscous_force(StepContext<D>& c) {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const auto regime = c[regime_in_];
    const auto mu = c[mu_in_];
    const auto a = c[a_];
    const auto uw = viscous_walls_ ? c[uw_] : std::span<const Vec<D>>();
    const auto& nl = c.neighbours;
    const double eta2 = 0.01 * h_ * h_;
    viscous_.resize(c.size());
    if (coulomb_bed_) bed_viscous_.resize(c.size());
    for_each_particle(c.size(), [&](std::size_t i) {
      viscous_[i].setZero();
      if (coulomb_bed_) bed_viscous_[i].setZero();
      if (kind[i] != kFluid) return;
      const bool sed_i = regime[i] != kWater;
      Vec<D> sum = Vec<D>::Zero(), bed = Vec<D>::Zero();
      const KernelRow kv(nl, i);
      for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
        const std::uint32_t j = nl.j[q];
        const bool wall = kind[j] != kFluid;
        const Vec<D> before = sum;
        double mu_j;
        if (wall) {
          if (!sed_i || !viscous_walls_) continue;
          mu_j = mu[i];  // no-slip at the wall's velocity, with the particle's viscosity
        } else {
          if (!sed_i && regime[j] == kWater) continue;
          mu_j = mu[j];
        }
        const double mij = stress_divergence_ ? mu_water_
                           : harmonic_        ? 2 * mu[i] * mu_j / (mu[i] + mu_j)
                                              : 0.5 * (mu[i] + mu_j);
        const Vec<D> xij = nl.displacement(x, i, q);
        const double r2 = xij.squaredNorm();
        const Vec<D> uj = wall ? uw[j] : u[j];
        sum += (m[j] * 2 * mij * kv.f(q) * r2 / (rho[i] * rho[j] * (r2 + eta2))) * (u[i] - uj);
        if (stress_divergence_) {
          // A wall particle's S is the particle's own stress over the wall's rho^2.
          const Vec<D> Si_x = plastic_stress_[i] * xij;
          sum += m[j] * kv.f(q) *
                 (wall ? Vec<D>((1 + rho[i] * rho[i] / (rho[j] * rho[j])) * Si_x)
                       : Vec<D>(Si_x + plastic_stress_[j] * xij));
        }
        if (coulomb_bed_ && (wall || regime[j] == kFixed)) bed += sum - before;
      }
      viscous_[i] = sum;
      if (coulomb_bed_) bed_viscous_[i] = bed;
      a[i] += sum;
    });
  }

  // Stage 3: the regime (docs/physics/sediment.md 8.5). A fixed particle at the wetted bed
  // surface is eroded when theta >= theta_c(Re*); with release "yield" a fixed particle is
  // also freed when its acceleration as a free particle exceeds the friction its
  // effective support can give, |a_i| > tan(phi) |a_p,i + (rho_w/rho_i) g| (a_p the
  // pressure part, a_i - g - viscous), or, away from the water, when mu < mu_max. A mobile
  // particle in the rigid regime (mu = mu_max) is fixed again: resting on the bed
  // (release "erosion"), or not sliding and slower than rest_speed ("yield"; with
  // rigid_regime "held" at any speed, so that the rigid regime does not creep at mu_max).
  // Fixed particles get u = a = 0.
  void regime(StepContext<D>& c) {
    const auto x = c[x_];
    const auto rho = c[rho_];
    const auto kind = c[kind_];
    const auto mu = c[mu_in_];
    const auto regime = c[regime_out_];
    const auto a = c[a_fix_];
    const auto u = c[u_fix_];
    const auto& nl = c.neighbours;
    const double nu = mu_water_ / rho_w_;
    const double roughness = 3 * d50_;
    long eroded = 0, released = 0, avalanched = 0;
    // erosion pickup_van_rijn: the time since the last evaluation, over which the surface of
    // the fixed bed is lowered at the pick-up rate (two evaluations a step: each its share)
    const double elapsed = std::max(0.0, c.time - last_regime_time_);
    last_regime_time_ = c.time;
    const auto scour = pickup_ ? c[scour_out_] : std::span<double>();
    const double bed_density = rho_grain_ * (1 - porosity_);  // grains per bed volume (kg/m^3)
    for (std::size_t i = 0; i < c.size(); ++i) {  // serial: counts, same for any thread count
      if (kind[i] != kFluid || regime[i] == kWater) continue;
      const Vec<D> pressure_part = a[i] - gravity_ - viscous_[i];
      const double support =
          tan_phi_ * (pressure_part + (pore_pressure_ ? rho_w_ / rho[i] : 0.0) * gravity_).norm();
      const bool slides = a[i].norm() > support;
      const bool rigid = mu[i] >= mu_max_ * (1 - 1e-12);
      if (regime[i] == kFixed) {
        bool release = yield_release_ && slides;
        const bool surface = top_[column_[i]] == long(i);
        // The angle of repose: the top of a column on a face steeper than phi slides off
        // (Mohr-Coulomb's infinite slope of cohesionless material, beta > phi).
        if (!release && avalanches(i, x)) {
          release = true;
          ++avalanched;
        }
        // The wetted bed surface: the nearest water particle above, its speed and height.
        double nearest = INFINITY, height = 0;
        Vec<D> flow = Vec<D>::Zero();
        if (erosion_ && surface)
          for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
            const std::uint32_t j = nl.j[q];
            if (kind[j] != kFluid || regime[j] != kWater) continue;
            const Vec<D> xji = -nl.displacement(x, i, q);
            if (xji[D - 1] <= 0 || xji.squaredNorm() >= nearest) continue;
            nearest = xji.squaredNorm();
            flow = u[j];
            height = std::max(xji[D - 1] - 0.5 * dp_, 0.25 * dp_);
          }
        if (std::isfinite(nearest)) {
          const double ustar = friction_velocity(flow.norm(), height, nu, roughness);
          const double theta = shields_number(ustar, rho_grain_, rho_w_, d50_, g_);
          const double critical =
              critical_shields_van_rijn(roughness * ustar / nu) * slope_factor(column_[i], x, flow);
          if (!release && theta >= critical) {
            // the switch frees the particle at once; the pick-up rate lowers the bed at
            // E/(rho_s (1 - n)) and frees the particle when the lowering reaches its layer, dp
            if (pickup_)
              scour[i] += elapsed *
                          pickup_rate_van_rijn(theta, critical, rho_grain_, rho_w_, d50_, g_, nu) /
                          bed_density;
            if (!pickup_ || scour[i] >= dp_) {
              release = true;
              ++eroded;
            }
          }
        } else if (yield_release_ && !rigid) {
          release = true;
        }
        if (release) {
          regime[i] = kMobile;
          ++released;
          if (pickup_) scour[i] = 0;
        }
      } else if (coulomb_bed_ && rests_on_bed(c, i) && coulomb_friction(c, i, pressure_part)) {
        // stopped by Coulomb friction on the bed: deposited where the bed is not steeper
        // than phi (on a steeper face it stays mobile, at rest while the friction holds it),
        // or with deposit "anywhere" wherever it stops, the avalanche then freeing the top
        // of a column on a face steeper than phi
        if (deposit_anywhere_ || !steeper_than_repose(column_[i], x)) regime[i] = kFixed;
      } else if (yield_release_) {
        if (rigid && !slides && (held_rigid_ || u[i].norm() < rest_speed_)) regime[i] = kFixed;
      } else if (rigid && rests_on_bed(c, i) && !steeper_than_repose(column_[i], x)) {
        regime[i] = kFixed;  // deposited: in the rigid regime on the fixed bed or a wall,
      }                      // where the bed is not steeper than phi
      if (regime[i] == kFixed) a[i].setZero(), u[i].setZero();
    }
    eroded_ += eroded;
    released_ += released;
    avalanched_ += avalanched;
  }

  // bed_friction coulomb: a mobile grain resting on the bed is held back by Coulomb friction
  // instead of the viscous drag of its bed pairs (fixed sediment and wall neighbours). The
  // friction, at most F = tan(phi) N with N = a_c . n the normal support (n the upward normal
  // of the bed-surface fit, a_c = a_p + (rho_w/rho_i) g the contact part of the pressure
  // acceleration a_p, without the pore water's buoyancy), opposes the trial velocity v = u +
  // a0 dt of the acceleration a0 without the bed pairs' drag, and stops the grain when |v| <=
  // F dt: the implicit update of a frictional contact (Cundall & Strack 1979, Geotechnique
  // 29:47). A block on a plane of slope beta then slides when tan(beta) > tan(phi). Returns
  // true when the grain is stopped (the caller deposits it where the bed is not steeper).
  bool coulomb_friction(const StepContext<D>& c, std::size_t i, const Vec<D>& pressure_part) {
    const auto a = c[a_fix_];
    const auto u = c[u_fix_];
    const auto x = c[x_];
    const auto rho = c[rho_];
    if (!(c.dt > 0)) return false;  // the evaluation before the first step
    const double buoyancy = pore_pressure_ ? rho_w_ / rho[i] : 0.0;
    // the normal support: the contact acceleration along the bed's upward normal (-grad z, 1)
    const Gradient g = bed_gradient(column_[i], x);
    Vec<D> normal;
    normal.template head<D - 1>() = -g;
    normal[D - 1] = 1;
    normal.normalize();
    const double support = std::max(0.0, (pressure_part + buoyancy * gravity_).dot(normal));
    const double friction = tan_phi_ * support;
    const Vec<D> a0 = a[i] - bed_viscous_[i];
    Vec<D> contact;
    const bool stopped = coulomb_contact(Vec<D>(u[i]), a0, friction, c.dt, contact);
    a[i] = contact;
    return stopped;
  }

  // True when a fixed sediment particle or a wall particle lies within 1.5 dp of i and
  // lower than it by dp/2 or more: i rests on the bed.
  bool rests_on_bed(const StepContext<D>& c, std::size_t i) const {
    const auto x = c[x_];
    const auto kind = c[kind_];
    const auto regime = c[regime_out_];
    const auto& nl = c.neighbours;
    for (std::size_t q = nl.begin(i); q < nl.end(i); ++q) {
      const std::uint32_t j = nl.j[q];
      if (kind[j] == kFluid && regime[j] != kFixed) continue;
      const Vec<D> xij = nl.displacement(x, i, q);
      if (xij[D - 1] >= 0.5 * dp_ && xij.squaredNorm() <= 2.25 * dp_ * dp_) return true;
    }
    return false;
  }

  std::pair<double, double> masses(const StepContext<D>& c) const {
    const auto regime = c[regime_in_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    double fixed = 0, mobile = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      if (regime[i] == kFixed) fixed += m[i];
      if (regime[i] == kMobile) mobile += m[i];
    }
    return {fixed, mobile};
  }

  double tan_phi_, friction_angle_, cohesion_, d50_, porosity_, mu_max_, mu_water_, rest_speed_;
  bool erosion_, pore_pressure_, harmonic_, stress_divergence_, yield_release_, held_rigid_,
      avalanche_, coulomb_bed_, overburden_, slope_correction_, pickup_, deposit_anywhere_,
      fixed_bed_repose_;
  std::string probe_name_;
  SampleClock clock_;
  int probe_ = -1;
  double rho_w_ = 1000, rho_sat_ = 0, rho_grain_ = 0, h_ = 0, dp_ = 0, g_ = 0;
  double initial_mass_ = 0;
  Vec<D> gravity_ = Vec<D>::Zero();
  bool in_sums_ = true, viscous_walls_ = true;
  long eroded_ = 0, released_ = 0, avalanched_ = 0;
  double last_regime_time_ = 0;  // time of the last regime stage (s)
  // The lattice columns across the up axis and the top sediment particle of each.
  std::array<double, 2> lo_{0, 0};
  std::array<long, 2> count_{1, 1};
  std::vector<long> top_, fixed_top_, column_;
  std::vector<double> floor_;    // the highest wall particle of each column
  std::vector<double> surface_;  // the bed surface of each column at the last step (NaN: bare)
  double front_ = -INFINITY, base_ = INFINITY;  // the sediment's reach along x_0 and its base
  std::vector<Vec<D>> bed_viscous_;     // the part of viscous_ from fixed and wall neighbours
  std::vector<Vec<D>> viscous_;         // the viscous part of each particle's acceleration
  std::vector<Matrix> plastic_stress_;  // 2 (mu - mu_w) e'/rho^2 (stress_divergence)
  ScalarField regime_, viscosity_, shear_rate_, effective_, scour_;
  VectorField wall_velocity_;
  Reading<VectorField> uw_;
  Writing<VectorField> uw_out_;
  Reading<VectorField> x_, u_;
  Reading<ScalarField> p_, rho_, m_, regime_in_, mu_in_;
  Reading<KindColumn> kind_;
  Writing<ScalarField> mu_out_, shear_out_, effective_out_, regime_out_, scour_out_;
  Writing<VectorField> a_, a_fix_, u_fix_;
};

}  // namespace
}  // namespace flumen::sediment

FLUMEN_PLUGIN(flumen_sediment, registry) {
  using namespace flumen;
  registry.add_component<sediment::MohrCoulombSediment>(
      {"sediment.mohr_coulomb",
       "sediment",
       "sediment phase: Mohr-Coulomb yield, Bingham-like viscosity, fixed bed, Shields erosion",
       "Manenti et al. (2012) J. Hydraul. Eng. 138(3):272; SPHERA documentation v10 sect. 4; "
       "van Rijn (1993); Morris et al. (1997); docs/physics/sediment.md",
       "tau_y = c' + max(p - p_w, 0) tan(phi), p_w = p_top + rho_w g (z_top - z)\n"
       "mu = min(mu_max, tau_y/(|gamma| + 1e-6) + mu_w), |gamma| = sqrt(2 e:e), e from the "
       "corrected gradient of u\n"
       "Du_i/Dt += sum_j m_j [2 mu_w F_ij r^2/(rho_i rho_j (r^2 + 0.01 h^2)) u_ij + (S_i + S_j) "
       "grad_i W_ij], S = 2 (mu - mu_w) e'/rho^2 (viscous_form stress_divergence); morris (the "
       "default): mu_w -> mu_ij, the pair's harmonic mean, and no S\n"
       "fixed (u = a = 0) from t = 0; release erosion: freed at the wetted bed surface when theta "
       "= "
       "rho_w u*^2/(g (rho_s - rho_w) d50) >= k theta_c(Re*) (van Rijn; k of the bed slope, "
       "Seminara et al. 2002), deposited when mu = mu_max "
       "on the bed; release yield: also freed when |a_i| > tan(phi) |a_p,i + (rho_w/rho_i) g| or "
       "mu < mu_max\n"
       "dt <= 0.125 h^2 rho/mu over the mobile sediment",
       {number("friction_angle", 30, "deg", "internal friction angle phi", 0, 60),
        number("cohesion", 0, "Pa", "effective cohesion c' (0 for sand)", 0, 1e7),
        number("d50", 1e-3, "m", "median grain diameter (erosion; k_s = 3 d50)", 1e-6, 1),
        number("porosity", 0.4, "-",
               "porosity n: the grains' density is (rho_sat - n rho_w)/(1 - n)", 0, 0.95),
        number("viscosity_limit", 0, "Pa s",
               "limiting viscosity mu_max of the rigid regime; 0: h rho_w c0/8, the largest "
               "whose viscous step 0.125 h^2 rho/mu_max is not below h/c0",
               0, 1e9),
        number("water_viscosity", 1e-3, "Pa s", "dynamic viscosity of the water mu_w", 0, 1e3),
        number("rest_speed", 0, "m/s",
               "with release yield and rigid_regime creeping, the speed below which a mobile "
               "particle in the rigid regime is fixed; 0: 0.01 sqrt(g dp)",
               0, 1e3),
        choice("erosion", "shields_van_rijn", {"shields_van_rijn", "pickup_van_rijn", "none"},
               "shields_van_rijn: a particle of the wetted bed surface is eroded (freed) as soon "
               "as theta >= theta_c; pickup_van_rijn: where theta >= theta_c the surface is "
               "lowered at van Rijn's (1984) pick-up rate E/(rho_s (1 - n)), and a particle is "
               "freed when the lowering reaches dp (an erosion rate that does not scale with "
               "dp); none: it yields by its viscosity like the rest"),
        choice("pore_pressure", "hydrostatic", {"hydrostatic", "none"},
               "hydrostatic: p_w from the bed surface (saturated, submerged sediment); none: dry "
               "material, p' = p"),
        choice("release", "erosion", {"erosion", "yield"},
               "what moves a fixed particle: erosion, only the erosion criterion at the wetted "
               "bed surface (SPHERA's fixed bed; a mobile particle in the rigid regime resting "
               "on the bed is deposited); yield, also the slide test and mu < mu_max away from "
               "the water (a bed without water, a Bingham plastic; experimental)"),
        choice("rigid_regime", "creeping", {"creeping", "held"},
               "with release yield, when a mobile particle in the rigid regime (mu = mu_max) is "
               "fixed again: creeping, when it is not sliding and slower than rest_speed (a "
               "Bingham plug moves at mu_max as a block); held, when it is not sliding, at any "
               "speed: no creep at the rate stress/mu_max, so that a granular deposit stops "
               "where it comes to rest whatever mu_max (the column collapse)"),
        boolean("avalanche", true,
                "the top particle of a column is freed where the bed surface (a line through "
                "the column tops within 3 dp) is steeper than phi: the angle of repose"),
        choice("bed_friction", "coulomb", {"coulomb", "viscous"},
               "how a mobile grain resting on the fixed bed or a wall is held back: coulomb, by "
               "Coulomb friction, at most tan(phi) times its normal support, in place of the "
               "viscous drag of its bed pairs (needs phi > 0); viscous, by that drag alone (at "
               "mu_max when rigid: the slump then depends on mu_max and dp)"),
        choice("deposit", "not_on_steep_faces", {"not_on_steep_faces", "anywhere"},
               "with bed_friction coulomb, where a mobile grain that friction stops is fixed "
               "again: not_on_steep_faces, where the bed surface is not steeper than phi (on a "
               "steeper face it rests mobile); anywhere, wherever it stops (the avalanche frees "
               "the top of a column on a face steeper than phi; experimental)"),
        choice("repose_surface", "top", {"top", "fixed_bed"},
               "with avalanche, the surface whose slope is held to phi: top, the highest "
               "sediment particle of each column, fixed or mobile (the avalanche frees the "
               "column's top where it is fixed); fixed_bed, the highest fixed particle, under "
               "any mobile grain resting on it (which then no longer shelters the fixed bed "
               "from the avalanche; experimental: the face's grains are freed and fixed again "
               "at every evaluation, so the face depends on the time scheme, and the coarse "
               "faces over-slump; docs/validation/sediment.md)"),
        boolean("slope_correction", true,
                "the critical Shields number on a sloping bed is k theta_c (Seminara et al. 2002, "
                "lift neglected): k = sin(phi - beta)/sin(phi) for a bed falling at beta along "
                "the flow, 1 on a flat bed, 0 on a face at phi; false: theta_c everywhere"),
        boolean("overburden_floor", true,
                "p' is at least the buoyant weight of the sediment above the particle in its "
                "column (the SPH pressure falls short within h of the bed surface); false: p' "
                "from the SPH pressure alone"),
        choice("viscosity_mean", "harmonic", {"harmonic", "arithmetic"},
               "mean viscosity of a pair: harmonic 2 mu_i mu_j/(mu_i + mu_j) (the smaller "
               "governs: water over sediment, a mobile layer over the fixed bed) or arithmetic "
               "(mu_i + mu_j)/2 (Morris et al. 1997); used by the morris form"),
        choice("viscous_form", "morris", {"morris", "stress_divergence"},
               "morris: the whole viscosity by Morris's pair term with the pair's mean "
               "viscosity; stress_divergence: the water's viscosity mu_w by Morris's term, the "
               "plastic part mu - mu_w as the SPH divergence of its stress 2 (mu - mu_w) e' "
               "(no pair mean: a Bingham plastic converges; granular slopes with mu_max >> mu_w "
               "over-slump, docs/validation/sediment.md)"),
        text("probe", "",
             "name of a probe file probes/<name>.csv of the fixed, mobile and flushed mass (kg, "
             "per metre in 2D), the flushed volume (m^3) and the eroded count; \"\": none"),
        number("probe_interval", 0.01, "s", "time between probe rows (0: every step)", 0, 1e6)}});
}
