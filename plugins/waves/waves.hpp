// Registration of the wave-flume components, each kept in a file of its own.
#pragma once

#include <sstream>
#include <string>

#include "flumen/registry.hpp"

namespace flumen::waves {

// A number as a message shows it: the shortest of 6 significant digits (0.5, not 0.500000).
inline std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void register_piston(Registry& registry);
void register_flap(Registry& registry);
void register_damping_zone(Registry& registry);
void register_wave_gauge(Registry& registry);

}  // namespace flumen::waves
