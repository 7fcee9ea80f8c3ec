// Entry points of libflumen_fluid.
#include "fluid_components.hpp"

FLUMEN_PLUGIN(flumen_fluid, registry) {
  flumen::fluid::register_continuity(registry);
  flumen::fluid::register_momentum(registry);
  flumen::fluid::register_weakly_compressible(registry);
}
