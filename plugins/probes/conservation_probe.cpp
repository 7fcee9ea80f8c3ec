// Conservation diagnostics of the fluid: mass, momentum, energy, density deviation, extent.
#include <cmath>

#include "flumen/sample_clock.hpp"
#include "probes.hpp"

namespace flumen {
namespace {

// Every `interval` seconds of simulated time, over the fluid particles
// (docs/physics/diagnostics.md 9.4):
//   M = sum m_i,  P = sum m_i u_i,
//   E = K + V + U,  K = sum m_i |u_i|^2/2,  V = -sum m_i g . x_i,  U = sum m_i e(rho_i),
// e(rho) = int p/rho^2 drho from rho0 (the elastic energy of the EOS), the largest
// |rho_i/rho0 - 1|, and the box that holds the fluid (its lowest and highest coordinates
// along each axis, for wall-penetration checks). Sums in particle order, one thread, so
// equal for any thread count. Writes probes/<name>.csv.
template <int D>
class ConservationProbe final : public Component<D> {
 public:
  explicit ConservationProbe(const Parameters& p)
      : name_(p.string("name")), interval_(p.number("interval")) {}
  void setup(SetupContext<D>& s) override {
    std::vector<std::string> columns = {"mass"};
    for (int k = 0; k < D; ++k) columns.push_back(std::string("p") + "xyz"[k]);
    for (const char* c : {"kinetic", "potential", "elastic", "energy", "density_deviation_max"})
      columns.push_back(c);
    for (int k = 0; k < D; ++k) columns.push_back(std::string("min_") + "xyz"[k]);
    for (int k = 0; k < D; ++k) columns.push_back(std::string("max_") + "xyz"[k]);
    probe_ = s.add_probe_output(name_, columns);
    auto st = s.add_stage({.name = "conservation:" + name_, .phase = Phase::observe});
    x_ = st.reads(field::position);
    u_ = st.reads(field::velocity);
    rho_ = st.reads(field::density);
    m_ = st.reads(field::mass);
    kind_ = st.reads(field::kind);
    st.run([this](StepContext<D>& c) {
      if (!clock_.due(c.time)) return;
      const auto row = sample(c);
      c.write_probe(probe_, row);
    });
  }

  void save_state(ComponentState& state) const override { clock_.save(state, "next_sample"); }
  void restore_state(const ComponentState& state) override { clock_.restore(state, "next_sample"); }

 private:
  std::vector<double> sample(const StepContext<D>& c) const {
    const auto x = c[x_];
    const auto u = c[u_];
    const auto rho = c[rho_];
    const auto m = c[m_];
    const auto kind = c[kind_];
    const Vec<D> g = c.constants.template gravity_vector<D>();
    const double rho0 = c.constants.density;
    double mass = 0, kinetic = 0, potential = 0, elastic = 0, deviation = 0;
    Vec<D> momentum = Vec<D>::Zero(), lo = Vec<D>::Constant(INFINITY),
           hi = Vec<D>::Constant(-INFINITY);
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (kind[i] != kFluid) continue;
      mass += m[i];
      momentum += m[i] * u[i];
      kinetic += 0.5 * m[i] * u[i].squaredNorm();
      potential -= m[i] * g.dot(x[i]);
      elastic += m[i] * c.eos.elastic_energy(rho[i]);
      deviation = std::max(deviation, std::abs(rho[i] / rho0 - 1));
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    std::vector<double> row = {mass};
    for (int k = 0; k < D; ++k) row.push_back(momentum[k]);
    for (double v : {kinetic, potential, elastic, kinetic + potential + elastic, deviation})
      row.push_back(v);
    for (int k = 0; k < D; ++k) row.push_back(lo[k]);
    for (int k = 0; k < D; ++k) row.push_back(hi[k]);
    return row;
  }
  std::string name_;
  double interval_;
  SampleClock clock_{interval_};
  int probe_ = -1;
  Reading<VectorField> x_, u_;
  Reading<ScalarField> rho_, m_;
  Reading<KindColumn> kind_;
};

}  // namespace

namespace probes {

void register_conservation(Registry& registry) {
  registry.add_component<ConservationProbe>(
      {"probe.conservation",
       "probe",
       "mass, momentum, energy (kinetic, potential, elastic), largest density deviation and "
       "the extent of the fluid",
       "docs/physics/diagnostics.md 9.4 (conservation checks, elastic energy e(rho))",
       "M = sum m_i,  P = sum m_i u_i,  E = sum m_i (|u_i|^2/2 - g . x_i + e(rho_i)),\n"
       "e(rho) = int_rho0^rho p/rho'^2 drho',  max |rho_i/rho0 - 1|,  min/max of x_i",
       {text("name", "conservation", "probe name: writes probes/<name>.csv"),
        number("interval", 0.01, "s", "simulated time between samples (0: every step)", 0, 1e9)}});
}

}  // namespace probes
}  // namespace flumen
