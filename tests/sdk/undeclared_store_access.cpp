// Must not compile: a stage reaches the particle store without declaring a field.
#include <flumen/registry.hpp>

namespace {
template <int D>
void body(flumen::StepContext<D>& c) {
  c.particles_.density()[0] = 1000;
}
template void body<2>(flumen::StepContext<2>&);
}  // namespace
