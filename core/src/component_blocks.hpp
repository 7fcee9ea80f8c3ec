// A component block of a scene, validated against its manifest before any code loads.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "flumen/parameters.hpp"
#include "flumen/plugin_catalog.hpp"
#include "flumen/scene.hpp"

namespace flumen {

// A component block of a scene, resolved against the catalog.
struct ResolvedComponent {
  std::string path, name;
  // The block's "name", when it gives one: several instances of one component then
  // coexist, each labelled "<type>[<name>]" (its stages, fields and figures).
  std::string instance;
  std::string label() const { return instance.empty() ? name : name + "[" + instance + "]"; }
  const CatalogEntry* entry = nullptr;
  Parameters params;
  bool enabled = true;  // "enabled": false: validated, not loaded, not run
};

// Checks the block at `path` (an object with a "type" naming a component of `kind`, or
// of any stage kind when `kind` is empty) and its parameters against the manifest's
// schema; throws InputError naming the JSON path.
ResolvedComponent resolve_component(const Scene& scene, const nlohmann::json& block,
                                    const std::string& path, const std::string& kind,
                                    const PluginCatalog& catalog);

}  // namespace flumen
