// A test plugin that throws a chosen kind of exception from a chosen place, so that the
// tests can show every such error becomes one message and an exit code, never a signal.
#include <stdexcept>

#include "flumen/error.hpp"
#include "flumen/registry.hpp"

namespace flumen {
namespace {

// Throws `error` ("input", "simulation", "standard", "unknown") with a message that
// names a key, as plugins are told to (docs/plugins.md).
[[noreturn]] void throw_kind(const std::string& error, const std::string& where) {
  const std::string text = "/error: thrown from " + where;
  if (error == "input") throw InputError(text);
  if (error == "simulation") throw SimulationError("thrown from " + where);
  if (error == "standard") throw std::out_of_range("thrown from " + where);
  throw 42;
}

// Throws at the place `where` names once the run reaches step `at_step`; writes a probe
// row every step before that (so a test can check that rows already written survive).
template <int D>
class ThrowingComponent final : public Component<D> {
 public:
  explicit ThrowingComponent(const Parameters& p)
      : where_(p.string("where")), error_(p.string("error")), at_step_(p.integer("at_step")) {
    if (where_ == "constructor") throw_kind(error_, where_);
  }
  void setup(SetupContext<D>& s) override {
    if (where_ == "setup") throw_kind(error_, where_);
    probe_ = s.add_probe_output("throwing_" + where_, {"step"});
    auto observer = s.add_stage({.name = "throwing_observer", .phase = Phase::observe});
    observer.reads(field::kind);
    observer.run([this](StepContext<D>& c) {
      if (where_ == "observe" && c.step >= at_step_) throw_kind(error_, where_);
      const double v = static_cast<double>(c.step);
      c.write_probe(probe_, std::span<const double>(&v, 1));
    });
    auto rates = s.add_stage({.name = "throwing_rates", .phase = Phase::rates});
    rates.reads(field::kind);
    rates.run([this](StepContext<D>& c) {
      step_ = c.step;
      if (where_ == "rates" && c.step >= at_step_) throw_kind(error_, where_);
    });
    s.add_time_step_limit("throwing_limit", [this](const ParticleStore<D>&) {
      if (where_ == "time_step_limit" && step_ >= at_step_) throw_kind(error_, where_);
      return 1e30;
    });
    s.add_summary_figure("throwing_figure", [this]() -> double {
      if (where_ == "summary_figure") throw_kind(error_, where_);
      return 1.0;
    });
  }

 private:
  std::string where_, error_;
  long at_step_;
  long step_ = 0;  // of the last rate evaluation
  int probe_ = -1;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_test_throwing, registry) {
  using namespace flumen;
  registry.add_component<ThrowingComponent>(
      {"test.throwing",
       "test",
       "throws a chosen exception from a chosen place (tests only)",
       "tests/unit/plugin_errors_test.cpp",
       "none",
       {choice("where", "observe",
               {"constructor", "setup", "rates", "observe", "time_step_limit", "summary_figure"},
               "where it throws"),
        choice("error", "input", {"input", "simulation", "standard", "unknown"},
               "what it throws: InputError, SimulationError, std::out_of_range, an int"),
        integer("at_step", 3, "the first step at which a stage or limit throws", 0, 1000000)}});
}
