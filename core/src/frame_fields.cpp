// The fields a scene chooses for its frames (/output/fields), beyond those always written,
// and the frame of a state that failed the guard.
#include <algorithm>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "flumen/error.hpp"
#include "simulation_impl.hpp"

namespace flumen {

using nlohmann::json;

namespace {
// The fields every frame holds.
const std::vector<std::string> kAlwaysWritten = {"position", "velocity", "density", "pressure",
                                                 "kind",     "id",       "group"};
}  // namespace

template <int D>
std::vector<FrameField> SimulationImpl<D>::all_frame_fields() const {
  std::vector<FrameField> available;
  for (const auto& f : particles_.fields()) {
    if (std::find(kAlwaysWritten.begin(), kAlwaysWritten.end(), f.name) != kAlwaysWritten.end())
      continue;
    available.push_back(
        {f.name, f.vector,
         f.vector ? particles_.find_vector(f.name).index : particles_.find_scalar(f.name).index});
  }
  return available;
}

template <int D>
void SimulationImpl<D>::choose_frame_fields() {
  // /output/fields: further columns for the frames, by name, or "all" of them. The
  // frames always hold position, velocity, density, pressure, kind, id and group.
  const auto& r = scene_.root;
  if (!r.contains("output") || !r.at("output").contains("fields")) return;
  const json& fields = r.at("output").at("fields");
  const std::vector<FrameField> available = all_frame_fields();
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
    if (std::find(kAlwaysWritten.begin(), kAlwaysWritten.end(), name) != kAlwaysWritten.end())
      continue;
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

template <int D>
void SimulationImpl<D>::write_failed_step(const std::string& out) const {
  const std::string path = (std::filesystem::path(out) / "failed_step.vtp").string();
  try {
    write_vtp_frame<D>(path, particles_, time_, all_frame_fields());
    spdlog::error("the state that failed the guard, at {}, is in {} (every field)", when(), path);
  } catch (const std::exception& e) {
    // The guard's own message matters more: this one only adds to it.
    spdlog::error("could not write the state that failed the guard: {}", e.what());
  }
}

template std::vector<FrameField> SimulationImpl<2>::all_frame_fields() const;
template std::vector<FrameField> SimulationImpl<3>::all_frame_fields() const;
template void SimulationImpl<2>::write_failed_step(const std::string&) const;
template void SimulationImpl<3>::write_failed_step(const std::string&) const;
template void SimulationImpl<2>::choose_frame_fields();
template void SimulationImpl<3>::choose_frame_fields();

}  // namespace flumen
