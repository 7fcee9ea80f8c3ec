// The constants of a scene (spacing, h, density, gravity, speeds) and its domain box.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "flumen/parameters.hpp"
#include "flumen/types.hpp"
#include "particle_state.hpp"

namespace flumen {

// From the validated /fluid, /discretisation and /domain sections and the depth of the
// fluid (for the default expected speed sqrt(2 g H), the dam-break front speed of
// Ritter's solution): every SceneConstants value but the support radius (the kernel's),
// and the domain with its periodic axes. Throws InputError naming the key of `file`.
template <int D>
SceneConstants read_scene_constants(const std::string& file, const Parameters& fluid,
                                    const Parameters& discretisation, double fluid_height);
template <int D>
DomainBox<D> read_domain(const std::string& file, const Parameters& domain);

// /domain/open: the faces through which fluid may leave, a name or an array of names
// ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max"; "left", "right", and "bottom",
// "top" for the up axis, the last one); not on a periodic axis. Sets box.open.
template <int D>
void read_open_faces(const std::string& file, const nlohmann::json& domain, DomainBox<D>& box);

}  // namespace flumen
