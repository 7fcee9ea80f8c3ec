// Registration of the solid-boundary family.
#pragma once

#include "flumen/registry.hpp"

namespace flumen::boundaries {

// The one key every wall method has: what the wall does for viscosity. For wall
// particles (dummy, dynamic, repulsive) it decides whether the viscosity components act
// between fluid and wall particles; ghost and semi-analytic walls apply it themselves.
inline ParameterSpec wall_viscosity(const std::string& default_value, const std::string& doc) {
  return choice("viscosity", default_value, {"no_slip", "free_slip"}, doc);
}

void register_dynamic(Registry& registry);
void register_dummy(Registry& registry);
void register_repulsive(Registry& registry);
void register_ghost(Registry& registry);
void register_semi_analytic(Registry& registry);

}  // namespace flumen::boundaries
