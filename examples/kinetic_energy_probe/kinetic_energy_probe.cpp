// Example plugin of the probe family: the kinetic energy and the largest speed of the
// fluid, sampled into probes/<name>.csv.
#include <flumen/parallel.hpp>
#include <flumen/registry.hpp>
#include <flumen/sample_clock.hpp>

#include <cmath>

namespace example {

using namespace flumen;

// K = sum over fluid particles of m_i |u_i|^2 / 2 (J; J per metre of span in 2D) and
// u_max = max over fluid particles of |u_i| (m/s), every `interval` of simulated time.
template <int D>
class KineticEnergyProbe final : public Component<D> {
 public:
  explicit KineticEnergyProbe(const Parameters& p)
      : name_(p.string("name")), clock_{p.number("interval")} {}

  void setup(SetupContext<D>& s) override {
    probe_ = s.add_probe_output(name_, {"kinetic_energy", "max_speed"});
    auto stage = s.add_stage({.name = "kinetic_energy:" + name_, .phase = Phase::observe});
    velocity_ = stage.reads(field::velocity);
    mass_ = stage.reads(field::mass);
    kind_ = stage.reads(field::kind);
    stage.run([this](StepContext<D>& c) {
      if (!clock_.due(c.time)) return;
      const auto u = c[velocity_];
      const auto m = c[mass_];
      const auto kind = c[kind_];
      // reduce_sum and reduce_max give the same bits for any thread count.
      const double energy = reduce_sum(u.size(), [&](std::size_t i) {
        return kind[i] == kFluid ? 0.5 * m[i] * u[i].squaredNorm() : 0.0;
      });
      const double speed = reduce_max(
          u.size(), 0.0, [&](std::size_t i) { return kind[i] == kFluid ? u[i].norm() : 0.0; });
      const double row[2] = {energy, speed};
      c.write_probe(probe_, row);
    });
  }
  // The clock is the probe's only state that changes during a run: a checkpoint keeps it,
  // so that a resumed run samples at the same times as one never stopped.
  void save_state(ComponentState& state) const override { clock_.save(state, "next_sample"); }
  void restore_state(const ComponentState& state) override { clock_.restore(state, "next_sample"); }

 private:
  std::string name_;
  SampleClock clock_;
  int probe_ = -1;
  Reading<VectorField> velocity_;
  Reading<ScalarField> mass_;
  Reading<KindColumn> kind_;
};

}  // namespace example

FLUMEN_PLUGIN(flumen_example_kinetic_energy_probe, registry) {
  using namespace flumen;
  registry.add_component<example::KineticEnergyProbe>(
      {"probe.kinetic_energy",
       "probe",
       "kinetic energy and largest speed of the fluid",
       "definition of kinetic energy",
       "K = sum_fluid m_i |u_i|^2 / 2; u_max = max_fluid |u_i|",
       {text("name", "kinetic_energy", "probe name: writes probes/<name>.csv"),
        number("interval", 0.01, "s", "simulated time between samples (0: every step)", 0, 1e9)}});
}
