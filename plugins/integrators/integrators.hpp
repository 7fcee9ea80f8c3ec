// Registration of the integrators, each kept in a file of its own.
#pragma once

#include "flumen/registry.hpp"

namespace flumen::integrators {

void register_symplectic(Registry& registry);
void register_velocity_verlet(Registry& registry);

}  // namespace flumen::integrators
