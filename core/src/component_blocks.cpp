// Resolving a scene's component blocks against the plugin catalog.
#include "component_blocks.hpp"

#include <algorithm>

#include "flumen/error.hpp"

namespace flumen {

ResolvedComponent resolve_component(const Scene& scene, const nlohmann::json& block,
                                    const std::string& path, const std::string& kind,
                                    const PluginCatalog& catalog) {
  if (!block.is_object() || !block.contains("type") || !block.at("type").is_string())
    throw InputError(
        scene_error(scene.file, path,
                    "expected an object with a \"type\" naming a " +
                        (kind.empty() ? std::string("component") : kind + " component")));
  ResolvedComponent c;
  c.path = path;
  c.name = block.at("type").get<std::string>();
  c.entry = catalog.find(c.name);
  if (!c.entry)
    throw InputError(
        scene_error(scene.file, path + "/type", catalog.unknown_message(c.name, kind)));
  const std::string& k = c.entry->info.kind;
  if (!kind.empty() && k != kind)
    throw InputError(scene_error(scene.file, path + "/type",
                                 "'" + c.name + "' is a " + k + " component, expected a " + kind));
  if (kind.empty() && (k == "kernel" || k == "eos" || k == "integrator" || k == "probe"))
    throw InputError(scene_error(scene.file, path + "/type",
                                 "'" + c.name + "' is a " + k + " component: name it under /" +
                                     (k == "probe" ? std::string("probes") : k)));
  // "enabled": false keeps a component in the scene, validated, but neither loads its
  // library nor runs it (components and probes only).
  if (block.contains("enabled")) {
    if (!block.at("enabled").is_boolean())
      throw InputError(scene_error(scene.file, path + "/enabled", "expected true or false"));
    if (kind == "kernel" || kind == "eos" || kind == "integrator")
      throw InputError(scene_error(scene.file, path + "/enabled",
                                   "the " + kind + " cannot be disabled; name another one"));
    c.enabled = block.at("enabled").get<bool>();
  }
  for (const auto& r : c.entry->info.retired) {
    if (!block.contains(r.key)) continue;
    const auto& v = block.at(r.key);
    if (r.value.empty())
      throw InputError(
          scene_error(scene.file, path + "/" + r.key,
                      "'" + r.key + "' is no longer a key of " + c.name + ": " + r.replacement));
    if (v.is_string() && v.get<std::string>() == r.value)
      throw InputError(scene_error(scene.file, path + "/" + r.key,
                                   "'" + r.value + "' is no longer a value of " + r.key + " (" +
                                       c.name + "): " + r.replacement));
  }
  // "name": the instance's name (probes also take it as their file name, a parameter).
  std::vector<std::string> core_keys = {"type", "enabled"};
  if (block.contains("name")) {
    const auto& n = block.at("name");
    if (!n.is_string() || n.get<std::string>().empty() ||
        n.get<std::string>().find_first_of("[]/@ ") != std::string::npos)
      throw InputError(scene_error(scene.file, path + "/name",
                                   "expected a name of letters, digits, '_', '-' or '.'"));
    c.instance = n.get<std::string>();
    const auto& schema = c.entry->info.schema;
    if (std::none_of(schema.begin(), schema.end(),
                     [](const ParameterSpec& s) { return s.key == "name"; }))
      core_keys.push_back("name");
  }
  c.params = validate_parameters(c.entry->info.schema, block, scene.file, path, c.name,
                                 scene.dimension, core_keys);
  return c;
}

}  // namespace flumen
