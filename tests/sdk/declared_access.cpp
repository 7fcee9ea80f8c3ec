// Compiles: a stage that writes through a Writing handle and reads through a Reading one.
#include <flumen/registry.hpp>

namespace {
template <int D>
void body(flumen::StepContext<D>& c, flumen::Reading<flumen::ScalarField> rho,
          flumen::Writing<flumen::ScalarField> drho) {
  c[drho][0] += c[rho][0];
}
template void body<2>(flumen::StepContext<2>&, flumen::Reading<flumen::ScalarField>,
                      flumen::Writing<flumen::ScalarField>);
}  // namespace
