// Registration of the WCSPH fluid equations (continuity, momentum).
#pragma once

#include "flumen/registry.hpp"

namespace flumen::fluid {

void register_continuity(Registry& registry);
void register_momentum(Registry& registry);

}  // namespace flumen::fluid
