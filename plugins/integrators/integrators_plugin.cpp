// The integrators library: symplectic position Verlet and velocity Verlet.
#include "integrators.hpp"

FLUMEN_PLUGIN(flumen_integrators, registry) {
  flumen::integrators::register_symplectic(registry);
  flumen::integrators::register_velocity_verlet(registry);
}
