// Surge-front probe: the largest coordinate reached by fluid particles along an axis.
#include <cmath>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "flumen/registry.hpp"

namespace flumen {
namespace {

// x_front = max over fluid particles of (x_i[axis] - origin) + dp/2: the particle centre
// plus half a spacing, i.e. the edge of its volume (as the dam-break literature measures
// the toe). Sampled every `interval` seconds of simulated time into probes/<name>.csv.
template <int D>
class FrontProbe final : public Component<D> {
 public:
  explicit FrontProbe(const Parameters& p)
      : name_(p.string("name")),
        interval_(p.number("interval")),
        origin_(p.number("origin")),
        axis_(static_cast<int>(p.integer("axis"))) {}
  void setup(SetupContext<D>& s) override {
    if (axis_ >= D)
      throw InputError("/axis: " + std::to_string(axis_) + " is not an axis of a " +
                       std::to_string(D) + "D scene");
    half_dp_ = 0.5 * s.constants().spacing;
    probe_ = s.add_probe_output(name_, {"x_front"});
    s.add_stage(
        {"front:" + name_, Phase::observe, {"position", "kind"}, {}, {}, [this](StepContext<D>& c) {
           if (c.time < next_ * (1 - 1e-9)) return;
           next_ += interval_;
           while (next_ <= c.time) next_ += interval_;
           const auto x = c.particles.position();
           const auto kind = c.particles.kind();
           const double front = reduce_max(x.size(), -INFINITY, [&](std::size_t i) {
             return kind[i] == kFluid ? x[i][axis_] : -INFINITY;
           });
           const double v = front - origin_ + half_dp_;
           c.write_probe(probe_, std::span<const double>(&v, 1));
         }});
  }

 private:
  std::string name_;
  double interval_, origin_;
  int axis_;
  double half_dp_ = 0, next_ = 0;
  int probe_ = -1;
};

}  // namespace
}  // namespace flumen

FLUMEN_PLUGIN(flumen_probes, registry) {
  using namespace flumen;
  registry.add_component<FrontProbe>(
      {"probe.front",
       "probe",
       "surge front: largest fluid coordinate along an axis, plus dp/2",
       "Koshizuka & Oka (1996); Martin & Moyce (1952)",
       {text("name", "front", "probe name: writes probes/<name>.csv"),
        number("interval", 0.001, "s", "simulated time between samples", 0, 1e9),
        number("origin", 0, "m",
               "coordinate the front is measured from (inner face of the back wall)"),
        integer("axis", 0, "axis along which the front advances (0 = x)", 0, 2)}});
}
