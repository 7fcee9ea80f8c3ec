// Finding plugins through their manifests, and loading only the libraries a scene needs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flumen/registry.hpp"

namespace flumen {

// A component as a manifest describes it (no code loaded).
struct CatalogEntry {
  ComponentInfo info;
  std::string library;   // absolute path of the shared library
  std::string manifest;  // path of the manifest that named it
};

// A loaded plugin library with the components it registered. The library handle is
// declared first so that it is destroyed last.
struct LoadedLibrary {
  std::shared_ptr<void> handle;
  Registry registry;
  std::string path;
};

// The plugin search path: --plugin-path entries, then FLUMEN_PLUGIN_PATH (colon
// separated), then the plugin folder beside the core library.
std::vector<std::string> plugin_search_path(const std::vector<std::string>& extra);
std::string default_plugin_dir();

// All components listed by the manifests on a search path.
class PluginCatalog {
 public:
  explicit PluginCatalog(const std::vector<std::string>& search_path);

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  const CatalogEntry* find(const std::string& name) const;
  // "unknown component 'x' ...; known <kind> components: a, b; did you mean 'b'?"
  std::string unknown_message(const std::string& name, const std::string& kind) const;

  // Loads (once) the library that provides `name`; checks ABI and build tag first.
  std::shared_ptr<LoadedLibrary> load(const CatalogEntry& entry) const;
  std::vector<std::string> loaded_libraries() const;

 private:
  std::vector<CatalogEntry> entries_;
  mutable std::vector<std::shared_ptr<LoadedLibrary>> loaded_;
};

// Loads a library and checks its ABI number and build tag against the host's.
std::shared_ptr<LoadedLibrary> load_plugin_library(const std::string& path);

// The manifest text (JSON) of a loaded library.
std::string manifest_json(const LoadedLibrary& library);

}  // namespace flumen
