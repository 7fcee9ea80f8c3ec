// The fields a scene chooses for its frames (/output/fields), beyond those always written.
#include <algorithm>

#include "flumen/error.hpp"
#include "simulation_impl.hpp"

namespace flumen {

using nlohmann::json;

template <int D>
void SimulationImpl<D>::choose_frame_fields() {
  // /output/fields: further columns for the frames, by name, or "all" of them. The
  // frames always hold position, velocity, density, pressure, kind, id and group.
  const auto& r = scene_.root;
  if (!r.contains("output") || !r.at("output").contains("fields")) return;
  const json& fields = r.at("output").at("fields");
  static const std::vector<std::string> always = {"position", "velocity", "density", "pressure",
                                                  "kind",     "id",       "group"};
  std::vector<FrameField> available;
  for (const auto& f : particles_.fields()) {
    if (std::find(always.begin(), always.end(), f.name) != always.end()) continue;
    available.push_back(
        {f.name, f.vector,
         f.vector ? particles_.find_vector(f.name).index : particles_.find_scalar(f.name).index});
  }
  std::string names;
  for (const auto& f : available) names += (names.empty() ? "" : ", ") + f.name;
  if (names.empty()) names = "none";
  if (fields.is_string() && fields.get<std::string>() == "all") {
    frame_fields_ = available;
    return;
  }
  if (!fields.is_array())
    throw InputError(scene_error(scene_.file, "/output/fields",
                                 "expected a list of field names or \"all\"; fields of this "
                                 "scene: " +
                                     names));
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const std::string at = "/output/fields/" + std::to_string(k);
    if (!fields[k].is_string())
      throw InputError(scene_error(scene_.file, at, "expected a field name"));
    const std::string name = fields[k].get<std::string>();
    if (std::find(always.begin(), always.end(), name) != always.end()) continue;
    auto it = std::find_if(available.begin(), available.end(),
                           [&](const FrameField& f) { return f.name == name; });
    if (it == available.end())
      throw InputError(scene_error(scene_.file, at,
                                   "unknown field '" + name + "'; fields of this scene: " + names +
                                       " (always written: position, velocity, density, "
                                       "pressure, kind, id, group)"));
    if (std::none_of(frame_fields_.begin(), frame_fields_.end(),
                     [&](const FrameField& f) { return f.name == name; }))
      frame_fields_.push_back(*it);
  }
}

template void SimulationImpl<2>::choose_frame_fields();
template void SimulationImpl<3>::choose_frame_fields();

}  // namespace flumen
