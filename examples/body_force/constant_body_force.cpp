// Example plugin: a constant body force per unit mass on fluid particles.
#include <flumen/parallel.hpp>
#include <flumen/registry.hpp>

namespace example {

using namespace flumen;

// Du_i/Dt += a for every fluid particle i (for example a pressure gradient driving a
// periodic channel, or a tilted gravity). Accumulates acceleration in the rates phase.
template <int D>
class ConstantBodyForce final : public Component<D> {
 public:
  explicit ConstantBodyForce(const Parameters& p) {
    for (int k = 0; k < D; ++k) a_[k] = p.vector("acceleration")[k];
  }
  void setup(SetupContext<D>& s) override {
    // Each declaration is also the handle through which the stage reaches the field.
    auto stage = s.add_stage({.name = "constant_body_force", .phase = Phase::rates});
    kind_ = stage.reads(field::kind);
    acceleration_ = stage.accumulates(field::acceleration, kFluid);
    stage.run([this](StepContext<D>& c) {
      const auto a = c[acceleration_];
      const auto kind = c[kind_];
      for_each_particle(c.size(), [&](std::size_t i) {
        if (kind[i] == kFluid) a[i] += a_;
      });
    });
  }

 private:
  Vec<D> a_;
  Reading<KindColumn> kind_;
  Writing<VectorField> acceleration_;
};

}  // namespace example

FLUMEN_PLUGIN(flumen_example_body_force, registry) {
  using namespace flumen;
  registry.add_component<example::ConstantBodyForce>(
      {"body_force.constant",
       "body_force",
       "constant acceleration added to every fluid particle",
       "Newton's second law per unit mass",
       "Du_i/Dt += a for every fluid particle",
       {required(vector("acceleration", {}, "m/s^2", "the acceleration vector"))}});
}
