// Registration of the WCSPH fluid equations (continuity, momentum, the fused pass).
#pragma once

#include "flumen/registry.hpp"

namespace flumen::fluid {

void register_continuity(Registry& registry);
void register_momentum(Registry& registry);
void register_weakly_compressible(Registry& registry);

}  // namespace flumen::fluid
