// Scene constants and the domain box from the core's scene sections.
#include "scene_constants.hpp"

#include <cmath>

#include "flumen/error.hpp"
#include "flumen/scene.hpp"

namespace flumen {

template <int D>
SceneConstants read_scene_constants(const std::string& file, const Parameters& fluid,
                                    const Parameters& disc, double fluid_height) {
  SceneConstants c;
  c.dimension = D;
  c.spacing = disc.number("spacing");
  c.smoothing_length = disc.number("smoothing_ratio") * c.spacing;
  c.density = fluid.number("density");
  const auto& g = fluid.vector("gravity");
  if (g.empty()) {
    c.gravity = {0, 0, 0};
    c.gravity[D - 1] = -9.81;
  } else {
    if (static_cast<int>(g.size()) != D)
      throw InputError(
          scene_error(file, "/fluid/gravity", "expected " + std::to_string(D) + " numbers"));
    for (int k = 0; k < D; ++k) c.gravity[k] = g[k];
  }
  c.fluid_height = fluid_height;
  const double gnorm = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] +
                                 c.gravity[2] * c.gravity[2]);
  c.expected_speed = fluid.number("expected_speed") > 0 ? fluid.number("expected_speed")
                                                        : std::sqrt(2 * gnorm * c.fluid_height);
  return c;
}

template <int D>
DomainBox<D> read_domain(const std::string& file, const Parameters& domain) {
  DomainBox<D> box;
  for (int k = 0; k < D; ++k) {
    box.lo[k] = domain.vector("min")[k];
    box.hi[k] = domain.vector("max")[k];
    if (!(box.hi[k] > box.lo[k]))
      throw InputError(scene_error(file, "/domain/max", "max must exceed min along every axis"));
  }
  for (char axis : domain.string("periodic")) {
    const int k = axis == 'x' ? 0 : axis == 'y' ? 1 : axis == 'z' ? 2 : 3;
    if (k >= D || box.period[k] > 0)
      throw InputError(scene_error(file, "/domain/periodic",
                                   std::string("'") + axis + "' is not an axis of a " +
                                       std::to_string(D) + "D scene, or repeats; use letters of " +
                                       (D == 2 ? "\"xy\"" : "\"xyz\"")));
    box.period[k] = box.hi[k] - box.lo[k];
  }
  return box;
}

template <int D>
void read_open_faces(const std::string& file, const nlohmann::json& domain, DomainBox<D>& box) {
  if (!domain.is_object() || !domain.contains("open")) return;
  const nlohmann::json& open = domain.at("open");
  const nlohmann::json names = open.is_string() ? nlohmann::json::array({open}) : open;
  std::string allowed;
  for (int f = 0; f < 2 * D; ++f) allowed += face_name(f, D).substr(0, 5) + ", ";
  allowed += "left, right, bottom, top";
  if (!names.is_array())
    throw InputError(
        scene_error(file, "/domain/open", "expected a face name or an array of them: " + allowed));
  for (std::size_t n = 0; n < names.size(); ++n) {
    const std::string at = "/domain/open/" + std::to_string(n);
    if (!names[n].is_string())
      throw InputError(scene_error(file, at, "expected a face name: " + allowed));
    const std::string name = names[n].get<std::string>();
    int face = -1;
    for (int f = 0; f < 2 * D; ++f)
      if (name == face_name(f, D).substr(0, 5)) face = f;
    if (name == "left") face = 0;
    if (name == "right") face = 1;
    if (name == "bottom") face = 2 * (D - 1);
    if (name == "top") face = 2 * (D - 1) + 1;
    if (face < 0)
      throw InputError(scene_error(file, at,
                                   "'" + name + "' is not a face of a " + std::to_string(D) +
                                       "D domain; faces: " + allowed));
    if (box.period[face / 2] > 0)
      throw InputError(scene_error(file, at,
                                   "'" + name + "' is on a periodic axis: fluid leaving there " +
                                       "re-enters at the other side"));
    box.open[face] = true;
  }
}

template void read_open_faces<2>(const std::string&, const nlohmann::json&, DomainBox<2>&);
template void read_open_faces<3>(const std::string&, const nlohmann::json&, DomainBox<3>&);

template SceneConstants read_scene_constants<2>(const std::string&, const Parameters&,
                                                const Parameters&, double);
template SceneConstants read_scene_constants<3>(const std::string&, const Parameters&,
                                                const Parameters&, double);
template DomainBox<2> read_domain<2>(const std::string&, const Parameters&);
template DomainBox<3> read_domain<3>(const std::string&, const Parameters&);

}  // namespace flumen
