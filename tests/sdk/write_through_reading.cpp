// Must not compile: a stage writes through the handle of a read-only declaration.
#include <flumen/registry.hpp>

namespace {
template <int D>
void body(flumen::StepContext<D>& c, flumen::Reading<flumen::ScalarField> rho) {
  c[rho][0] = 1000;
}
template void body<2>(flumen::StepContext<2>&, flumen::Reading<flumen::ScalarField>);
}  // namespace
